#pragma once
// Options shared by `hazsim sweep` and `hazsim run`: input files, plug-ins and threads.

#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/planners/plugin.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>
#include <vector>

namespace hazsim::cli {

struct ExperimentOptions {
  std::string scenario;
  ExperimentFiles files;
  std::vector<std::string> plugins;
  int threads = 0;
};

void add_experiment_options(CLI::App& command, ExperimentOptions& options);

//! The planners (built-ins and plug-ins) and the loaded experiment, destroyed in the right order:
//! the experiment, then the registry, then the plug-in libraries whose code they use.
struct ExperimentSession {
  std::vector<std::unique_ptr<PluginLibrary>> plugins;
  PlannerRegistry registry;
  std::unique_ptr<LoadedExperiment> loaded;
  const Experiment& experiment() const { return *loaded->experiment; }
};

std::unique_ptr<ExperimentSession> open_session(const ExperimentOptions& options, std::uint64_t runs_override = 0,
                                                std::optional<RecordsMode> records_override = std::nullopt);

} // namespace hazsim::cli
