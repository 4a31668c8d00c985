#pragma once
// The planners the Python module knows: the built-ins, plug-in libraries loaded with
// hazsim.load_plugin, and Python classes registered with hazsim.register_planner. Scenarios read
// from Python resolve their [[planners]] against this registry, and sweeps make planners from it.

#include "bindings.hpp"

#include "hazsim/planners/planner_registry.hpp"

#include <string>

namespace hazsim::python {

//! The module's registry (built-ins first).
const PlannerRegistry& planner_registry();

//! Runs a Python file of planners (a scenario's `python` key) in this interpreter, into the
//! module's registry; a file already run is not run again.
void load_python_planner_file(const std::string& file);

//! While alive, planners may be made from the registry on other threads, so it must not change:
//! hazsim.register_planner refuses meanwhile. Made and destroyed with the GIL held.
class RegistryInUse {
public:
  RegistryInUse();
  ~RegistryInUse();
  RegistryInUse(const RegistryInUse&) = delete;
  RegistryInUse& operator=(const RegistryInUse&) = delete;
};

} // namespace hazsim::python
