#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"

namespace hazsim {
namespace fs = std::filesystem;

namespace {
fs::path cache_file(const std::string& explicit_path, const fs::path& fallback, const char* what, const char* command) {
  const fs::path file = explicit_path.empty() ? fallback : fs::path(explicit_path);
  std::error_code error;
  if (!fs::exists(file, error)) {
    throw InputError(file.string(), "",
                     std::string("no such file: the scenario's modalities need the ") + what + " (make it with `" +
                         command + "`, or name it with --" + (std::string(what) == "vision cache" ? "vision" : "language") +
                         "-cache)");
  }
  return file;
}
} // namespace

std::unique_ptr<LoadedExperiment> load_experiment(const fs::path& scenario_file, const ExperimentFiles& files,
                                                  const PlannerRegistry& registry, std::uint64_t runs_override,
                                                  std::optional<RecordsMode> records_override) {
  Scenario scenario = load_scenario(scenario_file, registry);
  if (runs_override > 0) {
    scenario.runs = runs_override;
  }
  if (records_override) {
    scenario.records = *records_override;
  }
  auto loaded = std::make_unique<LoadedExperiment>();
  PerceptionInputs inputs;
  const fs::path dataset_file = paths::dataset_file(files.dataset);
  loaded->dataset = Dataset::load(dataset_file);
  inputs.dataset = &loaded->dataset;
  inputs.dataset_file = dataset_file.string();
  if (scenario_needs_language(scenario)) {
    const fs::path file =
        cache_file(files.language_cache, paths::default_language_cache(), "language cache", "hazsim perceive language");
    loaded->language = LanguageCache::load(file, loaded->dataset.keywords().size());
    inputs.language = &*loaded->language;
    inputs.language_file = file.string();
  }
  if (scenario_needs_vision(scenario)) {
    const fs::path file =
        cache_file(files.vision_cache, paths::default_vision_cache(), "vision cache", "hazsim perceive vision");
    loaded->vision = VisionCache::load(file, loaded->dataset.images().size());
    inputs.vision = &*loaded->vision;
    inputs.vision_file = file.string();
  }
  loaded->experiment.emplace(std::move(scenario), inputs);
  return loaded;
}

} // namespace hazsim
