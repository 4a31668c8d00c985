#include "hazsim/scenario/map_path.hpp"

#include "hazsim/core/paths.hpp"

namespace hazsim {
namespace fs = std::filesystem;

bool map_path_is_relative(std::string_view path) {
  return !path.starts_with(kDataPathPrefix) && !fs::path(path).is_absolute();
}

std::optional<fs::path> resolve_data_path(std::string_view path) {
  const auto root = paths::locate_data();
  if (!root) {
    return std::nullopt;
  }
  const fs::path rest(path.substr(kDataPathPrefix.size()));
  const fs::path in_root = root->directory / rest, in_cache = paths::cache_directory() / "data" / rest;
  std::error_code error;
  return fs::exists(in_root, error) || !fs::exists(in_cache, error) ? in_root : in_cache;
}

} // namespace hazsim
