#pragma once
// hazsim's Python module, one concept per file: each bind_* adds its classes and functions to the
// module, in the order module.cpp calls them (a class must be bound before a signature uses it).

#include <pybind11/pybind11.h>

namespace hazsim::python {

namespace py = pybind11;

void bind_errors(py::module_& module);    // errors.cpp: hazsim's exceptions as Python exceptions
void bind_views(py::module_& module);     // views.cpp: Graph, MissionStart, Query, RandomStream
void bind_planners(py::module_& module);  // planners.cpp: register_planner, make_planner, plug-ins
void bind_scenarios(py::module_& module); // scenarios.cpp: Scenario, load_scenario, replay
void bind_sweeps(py::module_& module);    // sweeps.cpp: sweep, study
void bind_results(py::module_& module);   // results.cpp: a results.h5 read as columns
void bind_env(py::module_& module);        // env.cpp: the C++ half of Env, a mission stepped by hand
void bind_vector_env(py::module_& module); // vector_env.cpp: the C++ half of VectorEnv, n missions at once

} // namespace hazsim::python
