#include "hazsim/map/igraph_pickle.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/core/python_tool.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/map/map_formats.hpp"

namespace hazsim {
namespace fs = std::filesystem;

bool is_pickle_name(const fs::path& file) {
  const fs::path extension = file.extension();
  return extension == ".p" || extension == ".pkl" || extension == ".pickle";
}

fs::path converted_pickle_map(const fs::path& pickle) {
  std::error_code error;
  if (!fs::is_regular_file(pickle, error)) {
    throw InputError(pickle.string(), "", "no such file");
  }
  // Named by content: the same pickle anywhere is converted once, an edited one again.
  const fs::path converted =
      paths::cache_directory() / "maps" / (pickle.stem().string() + "-" + sha256_file(pickle).substr(0, 16) + ".json");
  if (!fs::exists(converted, error)) {
    const std::string json = run_python_tool("tools/igraph_pickle_to_map.py", {pickle.string()}, pickle.string());
    fs::create_directories(converted.parent_path());
    write_file_atomically(converted, json);
  }
  return converted;
}

Graph read_igraph_pickle(const fs::path& pickle) { return read_node_link(converted_pickle_map(pickle)); }

} // namespace hazsim
