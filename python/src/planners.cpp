// Python planners in hazsim's engine, and hazsim's planners in Python.
//
// A Python planner is any object with next_vertex(query) (hazsim.Planner gives the other methods
// defaults). PythonPlanner adapts it to the C++ interface: every call takes the GIL, so a sweep
// with Python planners may run on many threads — the C++ planners in parallel, the Python calls one
// at a time — and gives the same results on any thread count, as every sweep does. A Python
// exception becomes a PlannerError with the exception's type, message and innermost line.

#include "planners.hpp"
#include "views.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/planners/planner_parameters.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/session/planner_session.hpp"
#include "hazsim/session/python_planners.hpp"

#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

namespace hazsim::python {
namespace {

// The module's planners, as the command line's (session/planner_session.hpp), for the life of the
// process. Leaked on purpose: its factories hold Python objects, which must not be released after
// the interpreter has finalised (as a static's destructor would), and planners made from a
// plug-in's code may live as long.
PlannerSession& planner_session() {
  static PlannerSession* session = new PlannerSession();
  return *session;
}

// The registry hazsim.register_planner writes into: the module's own, or, while a file of planners
// runs for another registry (the command line's, through its Python host), that one.
PlannerRegistry* served_registry = nullptr;

PlannerRegistry& mutable_registry() { return served_registry ? *served_registry : planner_session().registry(); }

int sweeps_in_progress = 0; // guarded by the GIL

// `call` would change the registry, which the threads of a running sweep read; `advice` says when to.
void require_no_sweep(const std::string& call, const std::string& advice) {
  if (sweeps_in_progress > 0) {
    throw std::runtime_error(call + ": a sweep is running; " + advice + " before sweeping");
  }
}

const PlannerInfo& registered(const std::string& name) {
  if (!mutable_registry().contains(name)) {
    throw py::key_error("no planner '" + name + "' is registered");
  }
  return mutable_registry().info(name);
}

// "ValueError: message (planner.py:12, in next_vertex)".
std::string python_error_text(const py::error_already_set& error) {
  std::string text = py::str(error.type().attr("__name__")).cast<std::string>() + ": " +
                     py::str(error.value()).cast<std::string>();
  if (error.trace()) {
    const py::list frames = py::module_::import("traceback").attr("extract_tb")(error.trace());
    if (!frames.empty()) {
      const py::object frame = frames[frames.size() - 1];
      text += " (" + py::str(frame.attr("filename")).cast<std::string>() + ":" +
              py::str(frame.attr("lineno")).cast<std::string>() + ", in " +
              py::str(frame.attr("name")).cast<std::string>() + ")";
    }
  }
  return text;
}

// Runs `call` holding the GIL; a Python exception leaves as std::runtime_error (the mission names
// the planner, run and step around it).
template <class Call> auto with_python(Call&& call) {
  py::gil_scoped_acquire gil;
  try {
    return call();
  } catch (py::error_already_set& error) {
    throw std::runtime_error(python_error_text(error));
  }
}

VertexIndex vertex_answer(const py::object& answer) {
  if (answer.is_none()) {
    return kNoVertex;
  }
  if (!py::isinstance<py::int_>(answer) || py::isinstance<py::bool_>(answer)) {
    throw std::runtime_error("next_vertex returned " + py::repr(answer).cast<std::string>() +
                             ", not a vertex index (an int) or hazsim.NO_VERTEX");
  }
  const auto value = answer.cast<long long>();
  if (value < 0 || value > static_cast<long long>(kNoVertex)) {
    throw std::runtime_error("next_vertex returned " + std::to_string(value) + ", not a vertex index");
  }
  return static_cast<VertexIndex>(value);
}

// explain(query)'s answer: {"candidates": [{"vertex", "entry_weight", "cost_to_exit", "arcs", "exit",
// "value"}, ...]} with optional "chosen", "tie" and "settled_by"; without "chosen" the choice is
// explained as the cheapest candidate (explain_cheapest, the rule of the built-in planners).
DecisionExplanation explanation_of(const py::handle answer) {
  if (!py::isinstance<py::dict>(answer) || !answer.contains("candidates")) {
    throw std::runtime_error("explain returned " + py::repr(answer).cast<std::string>() +
                             ", not None or a dict with 'candidates'");
  }
  const auto field = [](const py::handle table, const char* key, auto fallback) {
    return table.contains(key) ? table[key].cast<decltype(fallback)>() : fallback;
  };
  std::vector<DecisionCandidate> candidates;
  for (const py::handle entry : answer["candidates"]) {
    DecisionCandidate candidate;
    candidate.vertex = entry["vertex"].cast<VertexIndex>();
    candidate.entry_weight = field(entry, "entry_weight", 0.0);
    candidate.cost_to_exit = field(entry, "cost_to_exit", 0.0);
    candidate.arcs = field(entry, "arcs", std::uint32_t{0});
    candidate.exit = field(entry, "exit", kNoVertex);
    if (entry.contains("value")) {
      candidate.value = entry["value"].cast<double>();
    }
    candidates.push_back(candidate);
  }
  if (!answer.contains("chosen")) {
    return explain_cheapest(std::move(candidates));
  }
  DecisionExplanation explanation;
  explanation.candidates = std::move(candidates);
  explanation.chosen = answer["chosen"].is_none() ? kNoVertex : answer["chosen"].cast<VertexIndex>();
  explanation.tie = field(answer, "tie", false);
  explanation.settled_by = field(answer, "settled_by", std::string("cost"));
  return explanation;
}

class PythonPlanner final : public Planner {
public:
  PythonPlanner(py::object instance, std::size_t metric_count)
      : instance_(std::move(instance)), next_vertex_(instance_.attr("next_vertex")),
        begin_(method_or_null("begin_mission")), end_(method_or_null("end_mission")),
        report_(method_or_null("report_metrics")), explain_(method_or_null("explain")), metric_count_(metric_count) {}
  ~PythonPlanner() override {
    py::gil_scoped_acquire gil; // the last references to Python objects go with the GIL held
    instance_ = py::object();
    next_vertex_ = begin_ = end_ = report_ = explain_ = py::object();
  }

  void begin_mission(const MissionStart& start) override {
    with_python([&] {
      if (begin_) {
        const LeaseScope lease(std::make_shared<Lease>("this MissionStart"));
        begin_(start_view(start, lease.lease()));
      }
    });
  }

  VertexIndex next_vertex(const PlanningQuery& query) override {
    return with_python([&] {
      const LeaseScope lease(std::make_shared<Lease>("this query"));
      return vertex_answer(next_vertex_(query_view(query, lease.lease())));
    });
  }

  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override {
    if (!explain_) {
      return std::nullopt;
    }
    return with_python([&]() -> std::optional<DecisionExplanation> {
      const LeaseScope lease(std::make_shared<Lease>("this query"));
      const py::object answer = explain_(query_view(query, lease.lease()));
      return answer.is_none() ? std::nullopt : std::optional<DecisionExplanation>(explanation_of(answer));
    });
  }

  void end_mission(const MissionOutcome& outcome) override {
    with_python([&] {
      if (end_) {
        end_(py::dict(py::arg("end") = std::string(mission_end_name(outcome.end)), py::arg("steps") = outcome.steps,
                      py::arg("final_vertex") = outcome.final_vertex));
      }
    });
  }

  void report_metrics(std::span<double> values) const override {
    with_python([&] {
      if (!report_) {
        throw std::runtime_error("the planner declares metrics but has no report_metrics()");
      }
      const auto reported = report_().cast<std::vector<double>>();
      if (reported.size() != metric_count_) {
        throw std::runtime_error("report_metrics returned " + std::to_string(reported.size()) +
                                 " values for the " + std::to_string(metric_count_) + " declared metrics");
      }
      std::copy(reported.begin(), reported.end(), values.begin());
    });
  }

private:
  // The bound method, or a null object when the planner does not define it.
  py::object method_or_null(const char* name) const {
    return py::hasattr(instance_, name) ? py::object(instance_.attr(name)) : py::object();
  }

  py::object instance_, next_vertex_, begin_, end_, report_, explain_;
  std::size_t metric_count_;
};

ParameterValue parameter_value(const py::handle value, const std::string& name) {
  if (py::isinstance<py::bool_>(value)) {
    return value.cast<bool>();
  }
  if (py::isinstance<py::int_>(value)) {
    return value.cast<std::int64_t>();
  }
  if (py::isinstance<py::float_>(value)) {
    return value.cast<double>();
  }
  if (py::isinstance<py::str>(value)) {
    return value.cast<std::string>();
  }
  throw py::type_error("parameter '" + name + "': " + py::repr(value).cast<std::string>() +
                       " is not a bool, int, float or str");
}

py::object python_value(const ParameterValue& value) {
  return std::visit([](const auto& v) { return py::object(py::cast(v)); }, value);
}

// One declaration from hazsim.Parameter's fields (name, default, doc, minimum, maximum, choices).
ParameterSpec parameter_spec(const py::handle declaration) {
  const auto name = declaration.attr("name").cast<std::string>();
  const ParameterValue fallback = parameter_value(declaration.attr("default"), name);
  const auto doc = declaration.attr("doc").cast<std::string>();
  ParameterSpec spec = std::visit(
      [&](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return ParameterSpec::flag(name, v, doc);
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          return ParameterSpec::integer(name, v, doc);
        } else if constexpr (std::is_same_v<T, double>) {
          return ParameterSpec::number(name, v, doc);
        } else {
          return ParameterSpec::text(name, v, declaration.attr("choices").cast<std::vector<std::string>>(), doc);
        }
      },
      fallback);
  if (!declaration.attr("minimum").is_none()) {
    spec.at_least(declaration.attr("minimum").cast<double>());
  }
  if (!declaration.attr("maximum").is_none()) {
    spec.at_most(declaration.attr("maximum").cast<double>());
  }
  return spec;
}

void register_planner(const std::string& name, py::object factory, const py::list& declarations,
                      const std::string& description, const std::vector<std::pair<std::string, std::string>>& metrics) {
  require_no_sweep("register_planner", "register planners");
  std::vector<ParameterSpec> parameters;
  for (const py::handle declaration : declarations) {
    parameters.push_back(parameter_spec(declaration));
  }
  std::vector<MetricSpec> metric_specs;
  for (const auto& [metric, doc] : metrics) {
    metric_specs.push_back({metric, doc});
  }
  const std::size_t metric_count = metric_specs.size();
  // The factory is shared by every thread's planner; it is called, and released, with the GIL.
  auto shared_factory = std::shared_ptr<py::object>(new py::object(std::move(factory)), [](py::object* f) {
    py::gil_scoped_acquire gil;
    delete f;
  });
  PlannerFactory make = [shared_factory, metric_count](const PlannerParameters& resolved) -> std::unique_ptr<Planner> {
    return with_python([&] {
      py::dict keywords;
      for (const auto& [key, value] : resolved.values()) {
        keywords[py::str(key)] = python_value(value);
      }
      py::object instance = (*shared_factory)(**keywords);
      if (!py::hasattr(instance, "next_vertex")) {
        throw std::runtime_error("the factory returned " + py::repr(instance).cast<std::string>() +
                                 ", which has no next_vertex(query)");
      }
      return std::unique_ptr<Planner>(std::make_unique<PythonPlanner>(std::move(instance), metric_count));
    });
  };
  try {
    mutable_registry().add(name, description, std::move(parameters), std::move(make), {}, std::move(metric_specs));
  } catch (const std::invalid_argument& error) {
    throw py::value_error(std::string("register_planner: ") + error.what());
  }
}

// A planner of the registry called from Python (hazsim.make_planner): to drive an Env with a
// built-in planner, or to call one from a Python planner.
class PlannerHandle {
public:
  PlannerHandle(std::string name, std::unique_ptr<Planner> planner) : name_(std::move(name)), planner_(std::move(planner)) {}
  void begin_mission(const py::handle start) { planner_->begin_mission(start_of(start)); }
  VertexIndex next_vertex(const py::handle query) { return planner_->next_vertex(query_of(query)); }
  const std::string& name() const { return name_; }

private:
  std::string name_;
  std::unique_ptr<Planner> planner_;
};

py::dict planner_description(const PlannerInfo& info) {
  py::list parameters;
  for (const ParameterSpec& spec : info.parameters) {
    parameters.append(py::dict(py::arg("name") = spec.name, py::arg("type") = std::string(parameter_type_name(spec.type)),
                               py::arg("default") = python_value(spec.default_value),
                               py::arg("allowed") = spec.range_text(), py::arg("doc") = spec.doc));
  }
  py::list metrics;
  for (const MetricSpec& metric : info.metrics) {
    metrics.append(py::dict(py::arg("name") = metric.name, py::arg("doc") = metric.doc));
  }
  return py::dict(py::arg("name") = info.name, py::arg("description") = info.description,
                  py::arg("parameters") = parameters, py::arg("metrics") = metrics);
}

// Runs a Python file of planners here, in the interpreter that imported the module.
void run_in_this_interpreter(PlannerRegistry& registry, const char* file) {
  py::gil_scoped_acquire gil;
  // Serves `registry` while the file runs, and the previous one again however the run ends.
  struct Serving {
    PlannerRegistry* const previous;
    explicit Serving(PlannerRegistry& registry) : previous(served_registry) { served_registry = &registry; }
    ~Serving() { served_registry = previous; }
    Serving(const Serving&) = delete;
    Serving& operator=(const Serving&) = delete;
  } serving(registry);
  try {
    py::module_::import("runpy").attr("run_path")(file, py::arg("run_name") = "__hazsim_planners__");
  } catch (py::error_already_set& error) {
    throw InputError(file, "", python_error_text(error));
  }
}

} // namespace

const PlannerRegistry& planner_registry() { return mutable_registry(); }

void load_python_planner_file(const std::string& file) {
  require_no_sweep("a scenario's `python` key", "load the scenario");
  use_python_runner(&run_in_this_interpreter);
  planner_session().load_python(file);
}

RegistryInUse::RegistryInUse() { ++sweeps_in_progress; }
RegistryInUse::~RegistryInUse() { --sweeps_in_progress; }

void bind_planners(py::module_& module) {
  module.def(
      "_run_planner_file",
      [](const std::string& file, const py::capsule& registry) {
        require_no_sweep("_run_planner_file", "load Python planner files");
        run_in_this_interpreter(*registry.get_pointer<PlannerRegistry>(), file.c_str());
      },
      py::arg("file"), py::arg("registry"),
      "(the command line's Python host) runs a file of planners, registering them into `registry`");
  module.def("_register_planner", &register_planner, py::arg("name"), py::arg("factory"), py::arg("parameters"),
             py::arg("description"), py::arg("metrics"));
  module.def("planner_names", [] { return planner_registry().names(); }, "the registered planners, sorted");
  module.def("planner_info",
             [](const std::string& name) { return planner_description(registered(name)); },
             py::arg("name"), "a planner's description, parameters (name, type, default, allowed, doc) and metrics");
  module.def("load_plugin",
             [](const std::string& file) {
               require_no_sweep("load_plugin", "load plug-ins");
               planner_session().load_plugin(file);
             },
             py::arg("file"), "loads a C++ planner plug-in library (as hazsim --plugin does)");

  py::class_<PlannerHandle>(module, "PlannerHandle", "A registered planner, callable from Python")
      .def_property_readonly("name", &PlannerHandle::name)
      .def("begin_mission", &PlannerHandle::begin_mission, py::arg("start"))
      .def("next_vertex", &PlannerHandle::next_vertex, py::arg("query"));
  module.def(
      "make_planner",
      [](const std::string& name, const py::kwargs& parameters) {
        registered(name);
        PlannerParameters given;
        for (const auto& [key, value] : parameters) {
          const auto text = key.cast<std::string>();
          given.set(text, parameter_value(value, text));
        }
        return PlannerHandle(name, planner_registry().create(name, planner_registry().resolve(name, given)));
      },
      py::arg("name"), "a planner of the registry with these parameters (the rest at their defaults)");
}

} // namespace hazsim::python
