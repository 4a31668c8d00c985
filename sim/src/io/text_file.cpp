#include "hazsim/io/text_file.hpp"

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/core/error.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace hazsim {
namespace fs = std::filesystem;

void write_file_atomically(const fs::path& destination, std::string_view content) {
  AtomicFile file(destination);
  {
    std::ofstream out(file.temporary_path(), std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) {
      throw InputError(destination.string(), "", "write failed");
    }
  }
  file.commit();
}

std::ifstream open_input(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError(path.string(), "", std::string("cannot open: ") + std::strerror(errno));
  }
  return in;
}

std::string read_file(const fs::path& path) {
  std::ifstream in = open_input(path);
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) {
    throw InputError(path.string(), "", "read failed");
  }
  return std::move(content).str();
}

} // namespace hazsim
