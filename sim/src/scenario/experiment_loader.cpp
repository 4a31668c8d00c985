#include "hazsim/scenario/experiment_loader.hpp"

#include "hazsim/scenario/baseline.hpp"
#include "hazsim/scenario/comparisons.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// The file of a cache a modality needs: `what` names it ("vision cache"), `sense` the
// `hazsim perceive` command that makes it, `option` the command-line option that names it.
fs::path cache_file(const std::string& explicit_path, const fs::path& fallback, std::string_view what,
                    std::string_view sense, std::string_view option) {
  const fs::path file = explicit_path.empty() ? fallback : fs::path(explicit_path);
  std::error_code error;
  if (!fs::exists(file, error)) {
    throw InputError(file.string(), "",
                     fmt::format("no such file: the scenario's modalities need the {} (make it with `hazsim perceive "
                                 "{}`, or name it with {})",
                                 what, sense, option));
  }
  return file;
}

} // namespace

std::unique_ptr<LoadedExperiment> load_experiment(const fs::path& scenario_file, const ExperimentFiles& files,
                                                  const PlannerRegistry& registry, const ScenarioOverrides& overrides) {
  return load_experiment(load_scenario(scenario_file, registry), files, overrides);
}

std::unique_ptr<LoadedExperiment> load_experiment(Scenario scenario, const ExperimentFiles& files,
                                                  const ScenarioOverrides& overrides) {
  if (overrides.runs > 0) {
    scenario.runs = overrides.runs;
  }
  if (overrides.records) {
    scenario.records = *overrides.records;
  }
  if (overrides.baseline) {
    override_baseline(scenario, *overrides.baseline, "--baseline");
  }
  if (overrides.comparisons) {
    override_comparisons(scenario, *overrides.comparisons, "--compare");
  }
  const bool with_baseline = std::find(scenario.comparisons.begin(), scenario.comparisons.end(),
                                       kCompareWithBaseline) != scenario.comparisons.end();
  if (with_baseline && scenario.baseline.empty()) {
    throw UsageError(fmt::format("{}: compare \"baseline\" compares every cell with the baseline, and no baseline "
                                 "is named (baseline = \"\" or --baseline \"\")",
                                 paths::portable(scenario.file)));
  }
  if (overrides.precision) {
    if (!(*overrides.precision > 0 && *overrides.precision < 0.5)) {
      throw UsageError(fmt::format("--precision {}: a half-width must lie in (0, 0.5), e.g. 0.02", *overrides.precision));
    }
    scenario.precision = overrides.precision;
  }
  if (overrides.max_runs) {
    if (!scenario.precision) {
      throw UsageError("--max-runs caps a precision target's runs: give --precision too (or use --runs)");
    }
    scenario.max_runs = overrides.max_runs;
  }
  if (scenario.precision && overrides.runs > 0) {
    throw UsageError("--runs with a precision target: the runs are the target's; cap them with --max-runs");
  }
  apply_precision_target(scenario);
  auto loaded = std::make_unique<LoadedExperiment>();
  PerceptionInputs inputs;
  const fs::path dataset_file = paths::dataset_file(files.dataset);
  loaded->dataset = Dataset::load(dataset_file);
  inputs.dataset = &loaded->dataset;
  inputs.dataset_file = dataset_file.string();
  if (scenario_needs_language(scenario)) {
    const fs::path file =
        cache_file(files.language_cache, paths::default_language_cache(), "language cache", "language",
                   "--language-cache");
    loaded->language = LanguageCache::load(file, loaded->dataset.keywords().size());
    inputs.language = &*loaded->language;
    inputs.language_file = file.string();
  }
  if (scenario_needs_vision(scenario)) {
    const fs::path file =
        cache_file(files.vision_cache, paths::default_vision_cache(), "vision cache", "vision", "--vision-cache");
    loaded->vision = VisionCache::load(file, loaded->dataset.images().size());
    inputs.vision = &*loaded->vision;
    inputs.vision_file = file.string();
  }
  if (scenario_needs_tempering(scenario)) {
    const fs::path file = cache_file(files.tempering, paths::default_fusion_tempering(),
                                     "exponents of tempered fusion", "tempering", "--tempering");
    loaded->tempering = FusionTempering::load(file);
    inputs.tempering = &*loaded->tempering;
    inputs.tempering_file = file.string();
  }
  loaded->experiment.emplace(std::move(scenario), inputs);
  return loaded;
}

} // namespace hazsim
