#pragma once
//! \file experiment_session.hpp
//! A scenario loaded against the data with the planners of a front end: the experiment, then the
//! registry, then the plug-in libraries whose code they use, destroyed in that order.

#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/session/planner_session.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

struct ExperimentSession {
  PlannerSession planners;
  std::unique_ptr<LoadedExperiment> loaded;

  explicit ExperimentSession(const PlannerSources& sources) : planners(sources) {}
  const Experiment& experiment() const { return *loaded->experiment; }
  const PlannerRegistry& registry() const { return planners.registry(); }
};

//! Runs the Python planner files a scenario file names (its key `python`) into `planners`.
void load_scenario_python(const std::filesystem::path& scenario, PlannerSession& planners);

//! The scenario a command names — a scenario file, or a sweep's results.h5 or its directory (the
//! scenario it recorded, session/recorded_scenario.hpp) — read after running the Python planner
//! files it names (its key `python`) into `planners`, whose registry its [[planners]] are read against.
Scenario read_command_scenario(const std::filesystem::path& scenario, PlannerSession& planners);

//! Loads the plug-ins and Python planners, then the scenario (a scenario file, or a sweep's
//! results.h5 or its directory: the scenario it recorded, session/recorded_scenario.hpp) with its
//! data and the command's `overrides` (load_experiment).
std::unique_ptr<ExperimentSession> open_experiment_session(const std::filesystem::path& scenario,
                                                           const ExperimentFiles& files,
                                                           const PlannerSources& planners,
                                                           const ScenarioOverrides& overrides = {});

} // namespace hazsim
