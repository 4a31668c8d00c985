// hazsim's errors in Python: a bad scenario or results file is hazsim.InputError, a misuse
// hazsim.UsageError (both ValueErrors, carrying the CLI's one-line message), a planner that
// broke its contract or raised hazsim.PlannerError (a RuntimeError).

#include "bindings.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_parameters.hpp"

namespace hazsim::python {

void bind_errors(py::module_& module) {
  // Leaked on purpose: the exception types must outlive every module object that may raise them.
  static auto* input_error = new py::exception<InputError>(module, "InputError", PyExc_ValueError);
  static auto* usage_error = new py::exception<UsageError>(module, "UsageError", PyExc_ValueError);
  static auto* planner_error = new py::exception<PlannerError>(module, "PlannerError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) {
        std::rethrow_exception(error);
      }
    } catch (const PlannerError& e) { // before UsageError, its base
      (*planner_error)(e.what());
    } catch (const UsageError& e) {
      (*usage_error)(e.what());
    } catch (const InputError& e) {
      (*input_error)(e.what());
    } catch (const PlannerParameterError& e) {
      (*usage_error)(("parameter '" + e.key() + "': " + e.what()).c_str());
    }
  });
}

} // namespace hazsim::python
