#pragma once
// Options shared by `hazsim sweep` and `hazsim run`: input files, plug-ins and Python planners, threads.

#include "hazsim/session/experiment_session.hpp"
#include "hazsim/session/thread_count.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hazsim::cli {

struct ExperimentOptions {
  std::string scenario;
  ExperimentFiles files;
  PlannerSources planners;
  int threads = 0; //!< 0: OpenMP's own
};

void add_experiment_options(CLI::App& command, ExperimentOptions& options);
//! `--plugin LIB` and `--python FILE.py`, of every command that makes planners.
void add_planner_source_options(CLI::App& command, PlannerSources& sources);
//! The option `--threads`, of any command that simulates.
void add_threads_option(CLI::App& command, int& threads);
//! What `--threads N` asks for (nothing for 0).
std::optional<int> threads_asked(int threads);

//! The thread count the options ask for (for the whole command) and the loaded experiment.
struct CommandSession {
  ScopedThreadCount threads;
  std::unique_ptr<ExperimentSession> session;
  const Experiment& experiment() const { return session->experiment(); }
  const PlannerRegistry& registry() const { return session->registry(); }
};

std::unique_ptr<CommandSession> open_session(const ExperimentOptions& options, const ScenarioOverrides& overrides = {});

} // namespace hazsim::cli
