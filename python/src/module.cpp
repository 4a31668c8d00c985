// The extension `hazsim._hazsim`; the package `hazsim` (python/hazsim/__init__.py) wraps it.

#include "bindings.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/map/graph.hpp"

PYBIND11_MODULE(_hazsim, module) {
  namespace python = hazsim::python;
  module.doc() = "hazsim's C++ library: scenarios, sweeps, results, planners and stepped missions";
  module.attr("NO_VERTEX") = hazsim::kNoVertex;
  module.attr("__version__") = std::string(hazsim::build_info().version);
  module.attr("git_revision") = std::string(hazsim::build_info().git_revision);
  module.def("_home_directory", [] { return hazsim::paths::home_directory().string(); },
             "hazsim's home: the checkout, or share/hazsim of an install (its scenarios/, analysis/, docs/)");
  python::bind_errors(module);
  python::bind_views(module);
  python::bind_planners(module);
  python::bind_scenarios(module);
  python::bind_sweeps(module);
  python::bind_results(module);
  python::bind_env(module);
  python::bind_vector_env(module);
}
