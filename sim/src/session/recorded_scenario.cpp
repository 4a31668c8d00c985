#include "hazsim/session/recorded_scenario.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/results_file.hpp"

namespace hazsim {
namespace fs = std::filesystem;

namespace {

fs::path results_file(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error) ? path / "results.h5" : path;
}

} // namespace

bool names_results(const fs::path& path) {
  std::error_code error;
  const fs::path file = results_file(path);
  return file.extension() == ".h5" && fs::is_regular_file(file, error);
}

ScenarioSource recorded_scenario_source(const fs::path& path) {
  const fs::path file = results_file(path);
  const h5::Node root = h5::open_layout(file, kResultsFiletype, kResultsVersion);
  return scenario_source(root.string_attribute("scenario_text"),
                         paths::resolve_portable(root.string_attribute("scenario_file")));
}

} // namespace hazsim
