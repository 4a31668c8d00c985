#pragma once
// The cell an environment steps: a (planner, modality, τ) of the scenario, found by modality and τ.

#include "bindings.hpp"

#include "hazsim/scenario/experiment.hpp"

#include <optional>
#include <string>

namespace hazsim::python {

//! The first cell of (modality, τ), of `planner` when given; ValueError listing what the scenario
//! has when there is none. Observations, beliefs and danger depend on the run, the modality and τ
//! only, so the planner merely names the cell.
std::size_t find_env_cell(const Experiment& experiment, const std::string& modality, int tau,
                          const std::optional<std::string>& planner);

//! {planner, modality, tau} of a cell.
py::dict cell_dict(const Experiment& experiment, std::size_t cell);

} // namespace hazsim::python
