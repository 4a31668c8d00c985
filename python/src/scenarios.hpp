#pragma once
// hazsim.Scenario: a scenario file read with the module's planners, optionally with overrides of
// its keys, and the data it points into (the dataset and the perception caches its modalities need).

#include "bindings.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include <filesystem>
#include <memory>
#include <string>

namespace hazsim::python {

struct ScenarioHandle {
  std::filesystem::path file;
  ExperimentFiles files;
  std::unique_ptr<LoadedExperiment> loaded;
  const Experiment& experiment() const { return *loaded->experiment; }
};

//! Input files from a dict with the keys dataset, language_cache, vision_cache, tempering (each optional).
ExperimentFiles experiment_files(const py::dict& files);

//! `run` when the scenario has it, else IndexError.
std::uint64_t require_run(const Experiment& experiment, std::uint64_t run);

//! A mission's record as a dict: end, success, steps, replans, time, path_length, final_vertex
//! (its index) and final_vertex_id.
py::dict record_dict(const Experiment& experiment, const MissionRecord& record);

} // namespace hazsim::python
