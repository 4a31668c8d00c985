#include "experiment_options.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim::cli {

void add_experiment_options(CLI::App& command, ExperimentOptions& options) {
  command.add_option("scenario", options.scenario, "scenario TOML file")->required();
  command.add_option("--dataset", options.files.dataset, "dataset file (default: dataset.h5 in the cache)");
  command.add_option("--language-cache", options.files.language_cache,
                     "language cache (default: <results>/perception/language_cache.h5)");
  command.add_option("--vision-cache", options.files.vision_cache,
                     "vision cache (default: <results>/perception/vision_cache.h5)");
  command.add_option("--tempering", options.files.tempering,
                     "exponents of tempered fusion for VLt-k (default: results/perception/fusion_tempering.h5)");
  command.add_option("--plugin", options.plugins, "a planner plug-in library to load (repeatable)");
  command.add_option("--threads", options.threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
      ->check(CLI::Range(1, 4096));
}

std::unique_ptr<ExperimentSession> open_session(const ExperimentOptions& options, std::uint64_t runs_override,
                                                std::optional<RecordsMode> records_override) {
#ifdef _OPENMP
  if (options.threads > 0) {
    omp_set_num_threads(options.threads);
  }
#endif
  auto session = std::make_unique<ExperimentSession>();
  session->registry = PlannerRegistry::with_builtins();
  for (const std::string& plugin : options.plugins) {
    session->plugins.push_back(std::make_unique<PluginLibrary>(plugin, session->registry));
  }
  session->loaded = load_experiment(options.scenario, options.files, session->registry, runs_override, records_override);
  return session;
}

} // namespace hazsim::cli
