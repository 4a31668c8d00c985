#include "fuzz_support.hpp"

#include <fstream>
#include <unistd.h>

namespace hazsim::fuzz {
namespace fs = std::filesystem;

fs::path scratch_file(std::string_view suffix) {
  const fs::path directory = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
  return directory / ("hazsim-fuzz-" + std::to_string(::getpid()) + std::string(suffix));
}

void write_bytes(const fs::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

} // namespace hazsim::fuzz
