#include "experiment_options.hpp"

namespace hazsim::cli {

void add_threads_option(CLI::App& command, int& threads) {
  command.add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));
}

std::optional<int> threads_asked(int threads) { return threads > 0 ? std::optional<int>(threads) : std::nullopt; }

void add_experiment_options(CLI::App& command, ExperimentOptions& options) {
  command.add_option("scenario", options.scenario,
                     "scenario TOML file, or a sweep's results.h5 (or its directory): the scenario it recorded")
      ->required();
  command.add_option("--dataset", options.files.dataset, "dataset file (default: dataset.h5 in the cache)");
  command.add_option("--language-cache", options.files.language_cache,
                     "language cache (default: <results>/perception/language_cache.h5)");
  command.add_option("--vision-cache", options.files.vision_cache,
                     "vision cache (default: <results>/perception/vision_cache.h5)");
  command.add_option("--tempering", options.files.tempering,
                     "exponents of tempered fusion for VLt-k (default: results/perception/fusion_tempering.h5)");
  add_planner_source_options(command, options.planners);
  add_threads_option(command, options.threads);
}

void add_planner_source_options(CLI::App& command, PlannerSources& sources) {
  command.add_option("--plugin", sources.plugins, "a planner plug-in library to load (repeatable)");
  command.add_option("--python", sources.python,
                     "a Python file whose hazsim.register_planner calls add planners (repeatable; docs/python.md)");
}

std::unique_ptr<CommandSession> open_session(const ExperimentOptions& options, const ScenarioOverrides& overrides) {
  auto command = std::unique_ptr<CommandSession>(new CommandSession{ScopedThreadCount(threads_asked(options.threads)), nullptr});
  command->session = open_experiment_session(options.scenario, options.files, options.planners, overrides);
  return command;
}

} // namespace hazsim::cli
