// hazsim's Python host: the library the command line loads for `--python FILE.py`
// (session/python_planners.hpp). It embeds the interpreter (pybind11's embedding) when the process
// has none, imports the hazsim package installed beside it, and has the module run the file with
// hazsim.register_planner writing into the command's registry. The interpreter stays for the life of the process — the
// planners hold its objects — and the command's threads take its GIL per call, as in the module.

#include "hazsim/core/error.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/session/python_planners.hpp"

#include <pybind11/embed.h>

#include <dlfcn.h>

#include <filesystem>
#include <string>

namespace py = pybind11;

namespace {

// The directory holding the hazsim package: this library lives in the package's own directory.
std::string package_parent() {
  Dl_info info{};
  dladdr(reinterpret_cast<const void*>(&package_parent), &info);
  return std::filesystem::path(info.dli_fname).parent_path().parent_path().string();
}

} // namespace

extern "C" __attribute__((visibility("default"))) void hazsim_load_python_planners(hazsim::PlannerRegistry& registry,
                                                                                    const char* file) {
  const bool embedding = !Py_IsInitialized();
  if (embedding) {
    // No signal handlers: the command line keeps its own (an interrupted sweep stops at a block).
    py::initialize_interpreter(false);
  }
  {
    const py::gil_scoped_acquire gil;
    try {
      py::module_::import("sys").attr("path").attr("insert")(0, package_parent());
      // The module runs the file (and words its errors: "file: ValueError: … (file.py:12, in …)").
      py::module_::import("hazsim._hazsim").attr("_run_planner_file")(file, py::capsule(&registry));
    } catch (py::error_already_set& error) {
      const std::string message = py::str(error.value()).cast<std::string>();
      throw hazsim::InputError(error.matches(py::module_::import("hazsim._hazsim").attr("InputError"))
                                   ? message
                                   : std::string(file) + ": " + message);
    }
  }
  if (embedding) {
    PyEval_SaveThread(); // the GIL is free for the command's threads from now on
  }
}
