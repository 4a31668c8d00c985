#include "hazsim/scenario/map_path.hpp"

#include <filesystem>

namespace hazsim {

bool map_path_is_relative(std::string_view path) {
  return !path.starts_with(kDataPathPrefix) && !std::filesystem::path(path).is_absolute();
}

} // namespace hazsim
