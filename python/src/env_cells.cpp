#include "env_cells.hpp"

#include <fmt/format.h>

#include <set>

namespace hazsim::python {

std::size_t find_env_cell(const Experiment& experiment, const std::string& modality, int tau,
                          const std::optional<std::string>& planner) {
  std::set<std::string> modalities;
  for (const PlannerSpec& spec : experiment.scenario().planners) {
    if (planner && *planner != spec.label) {
      continue;
    }
    if (const std::optional<std::size_t> cell = experiment.find_cell(spec.label, modality, tau)) {
      return *cell;
    }
    for (const Modality& m : spec.modalities) {
      modalities.insert(m.name());
    }
  }
  throw py::value_error(fmt::format("the scenario has no cell with modality '{}' and τ = {}{} (its modalities: {}; "
                                    "its τ values: {})",
                                    modality, tau, planner ? " of planner '" + *planner + "'" : "",
                                    fmt::join(modalities, ", "), fmt::join(experiment.scenario().taus, ", ")));
}

py::dict cell_dict(const Experiment& experiment, std::size_t cell) {
  const Cell& c = experiment.cells()[cell];
  return py::dict(py::arg("planner") = experiment.scenario().planners[c.planner].label,
                  py::arg("modality") = c.modality.name(), py::arg("tau") = c.tau);
}

} // namespace hazsim::python
