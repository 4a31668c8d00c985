#include "hazsim/scenario/scenario_loader.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/scenario/map_path.hpp"

#include <fmt/format.h>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// "@data/…" is relative to the data directory; anything else to the directory of the scenario
// file that names it.
fs::path resolve_path(const std::string& path, const fs::path& scenario_file, const std::string& place) {
  if (map_path_is_relative(path)) {
    return scenario_file.parent_path() / path;
  }
  if (path.starts_with(kDataPathPrefix)) {
    const auto resolved = resolve_data_path(path);
    if (!resolved) {
      throw InputError(scenario_file.string(), place, std::string(kNoDataDirectory));
    }
    return *resolved;
  }
  return path; // absolute
}

} // namespace

ResolvedMap read_referenced_map(const MapReference& reference) {
  const fs::path map_file = resolve_path(reference.file, reference.scenario_file, reference.file_place);
  const fs::path edges_file = reference.edges.empty() ? fs::path()
                                                      : resolve_path(reference.edges, reference.edges_scenario_file,
                                                                     reference.edges_place);
  // A file that is not there is the scenario's mistake: named at its key, with where it was looked for.
  const auto require = [](const fs::path& file, const std::string& written, const fs::path& scenario,
                          const std::string& place) {
    std::error_code error;
    if (!fs::is_regular_file(file, error)) {
      throw InputError(scenario.string(), place,
                       fmt::format("the map file '{}' is not there (looked for {})", written, file.string()));
    }
  };
  require(map_file, reference.file, reference.scenario_file, reference.file_place);
  if (!edges_file.empty()) {
    require(edges_file, reference.edges, reference.edges_scenario_file, reference.edges_place);
  }
  ResolvedMap resolved{read_map(map_file, edges_file), "", ""};
  resolved.content_key = "sha256 " + sha256_file(map_file);
  resolved.source = fmt::format("{} ({})", paths::portable(map_file), resolved.content_key);
  if (map_form(map_file) == MapForm::authors) {
    const fs::path edges = edges_file.empty() ? authors_edges_file(map_file) : edges_file;
    const std::string edges_key = "sha256 " + sha256_file(edges);
    resolved.source += fmt::format(", {} ({})", paths::portable(edges), edges_key);
    resolved.content_key += ", edges " + edges_key;
  }
  return resolved;
}

Scenario load_scenario(const fs::path& file, const PlannerRegistry& registry) {
  return parse_scenario(read_scenario_source(file), registry, read_referenced_map);
}

} // namespace hazsim
