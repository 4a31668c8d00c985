// Reading scenarios from Python. Overrides are given as Python values in the shape of the TOML
// file — load_scenario(path, runs=100, planners=[{"name": "risk-aware", "modalities": ["VL-10"]}])
// — and written into the file's text as its top-level keys (the study's own way of deriving a
// scenario), so the scenario a sweep records is a TOML file that reads back to the same thing.

#include "scenarios.hpp"
#include "planners.hpp"
#include "views.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/results/mission_trace_json.hpp"
#include "hazsim/scenario/scenario_keys.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/scenario/scenario_source.hpp"
#include "hazsim/study/generated_scenario.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>
#include <toml++/toml.h>

#include <functional>
#include <vector>

namespace hazsim::python {
namespace {

// numpy scalars (numpy.int64, numpy.float64, numpy.bool_) as the Python values they hold.
py::object plain(py::handle value) {
  if (py::hasattr(value, "dtype") && py::hasattr(value, "item") && !py::hasattr(value, "__len__")) {
    return value.attr("item")();
  }
  return py::reinterpret_borrow<py::object>(value);
}

toml::table toml_table(const py::dict& values, const std::string& prefix);
toml::array toml_array(py::handle values, const std::string& key);

// Where store_toml puts a value: one callback per TOML type. (Not a template on the callback: the
// recursion through tables and arrays would instantiate it without end.)
struct TomlStore {
  std::function<void(toml::value<bool>)> flag;
  std::function<void(toml::value<std::int64_t>)> integer;
  std::function<void(toml::value<double>)> number;
  std::function<void(toml::value<std::string>)> text;
  std::function<void(toml::table)> table;
  std::function<void(toml::array)> array;
};

// Stores the TOML value of a Python value; `key` names it in errors.
void store_toml(py::handle raw, const std::string& key, const TomlStore& store) {
  const py::object value = plain(raw);
  if (py::isinstance<py::bool_>(value)) {
    store.flag(toml::value<bool>(value.cast<bool>()));
  } else if (py::isinstance<py::int_>(value)) {
    store.integer(toml::value<std::int64_t>(value.cast<std::int64_t>()));
  } else if (py::isinstance<py::float_>(value)) {
    store.number(toml::value<double>(value.cast<double>()));
  } else if (py::isinstance<py::str>(value)) {
    store.text(toml::value<std::string>(value.cast<std::string>()));
  } else if (py::isinstance<py::dict>(value)) {
    store.table(toml_table(value.cast<py::dict>(), key + "."));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) || py::hasattr(value, "tolist")) {
    store.array(toml_array(py::hasattr(value, "tolist") ? value.attr("tolist")() : value, key));
  } else {
    throw py::type_error(fmt::format("override '{}': {} is not a TOML value (bool, int, float, str, list or dict)",
                                     key, py::repr(value).cast<std::string>()));
  }
}

template <class Put> TomlStore store_with(const Put& put) { return TomlStore{put, put, put, put, put, put}; }

toml::table toml_table(const py::dict& values, const std::string& prefix) {
  toml::table table;
  for (const auto& [name, item] : values) {
    const auto text = py::str(name).cast<std::string>();
    store_toml(item, prefix + text, store_with([&](auto v) { table.insert_or_assign(text, std::move(v)); }));
  }
  return table;
}

toml::array toml_array(py::handle values, const std::string& key) {
  toml::array array;
  std::size_t i = 0;
  for (const py::handle item : values) {
    store_toml(item, key + "[" + std::to_string(i++) + "]", store_with([&](auto v) { array.push_back(std::move(v)); }));
  }
  return array;
}

toml::table override_table(const py::dict& overrides) { return toml_table(overrides, ""); }


std::string key_list(const py::dict& overrides) {
  std::string keys;
  for (const auto& [name, value] : overrides) {
    if (!keys.empty()) {
      keys += ", ";
    }
    keys += py::str(name).cast<std::string>(); // (not a + b: GCC 12 warns falsely of an overflow there)
  }
  return keys;
}

// The scenario text with the overrides applied (the file's own text without any).
// With `extends`, the merged scenario, which reads the same beside the file (scenario_source.hpp).
std::string scenario_text(const std::filesystem::path& file, const py::dict& overrides) {
  const std::string text = read_scenario_source(file).text;
  if (overrides.empty()) {
    return text;
  }
  return scenario_text_with_overrides(text, file, override_table(overrides),
                                      "# " + file.string() + " with overrides from Python: " + key_list(overrides));
}

std::shared_ptr<ScenarioHandle> load(const std::filesystem::path& file, const py::dict& overrides,
                                     const py::dict& files) {
  auto handle = std::make_shared<ScenarioHandle>();
  handle->file = file;
  handle->files = experiment_files(files);
  // Its own Python planners first (the key `python`), which its [[planners]] may name.
  const ScenarioSource source = overrides.empty() ? read_scenario_source(file)
                                                  : scenario_source(scenario_text(file, overrides), file);
  for (const std::string& planners : scenario_python_files(source)) {
    load_python_planner_file(planners);
  }
  Scenario scenario = [&] {
    if (overrides.empty()) { // the file as the CLI reads it, its `extends` chain included
      return load_scenario(file, planner_registry());
    }
    const std::string text = scenario_text(file, overrides);
    try {
      return parse_scenario(text, file, planner_registry(), read_referenced_map);
    } catch (const InputError& error) {
      // The lines are those of the text with the overrides applied, which the caller can print.
      throw InputError(fmt::format("{} (lines of the scenario with the overrides {}: hazsim.scenario_text(path, "
                                   "**overrides))",
                                   error.what(), key_list(overrides)));
    }
  }();
  handle->loaded = load_experiment(std::move(scenario), handle->files);
  return handle;
}

py::list cell_list(const Experiment& experiment) {
  py::list cells;
  for (const Cell& cell : experiment.cells()) {
    const PlannerSpec& spec = experiment.scenario().planners[cell.planner];
    cells.append(py::dict(py::arg("planner") = spec.label, py::arg("planner_name") = spec.name,
                          py::arg("modality") = cell.modality.name(), py::arg("tau") = cell.tau));
  }
  return cells;
}

py::dict replay(const std::shared_ptr<ScenarioHandle>& handle, const std::string& planner,
                const std::string& modality, int tau, std::uint64_t run, bool trace) {
  const Experiment& experiment = handle->experiment();
  require_run(experiment, run);
  const std::size_t cell = experiment.require_cell(planner, modality, tau);
  std::vector<TraceEntry> entries;
  std::vector<double> metrics;
  const MissionRecord record =
      replay_mission(experiment, planner_registry(), cell, run, trace ? &entries : nullptr, &metrics);
  py::dict result = record_dict(experiment, record);
  const std::vector<MetricSpec>& declared = experiment.scenario().planners[experiment.cells()[cell].planner].metrics;
  py::dict metric_values;
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    metric_values[py::str(declared[k].name)] = metrics[k];
  }
  result["metrics"] = metric_values;
  if (trace) {
    result["trace"] =
        py::module_::import("json").attr("loads")(mission_trace_json(experiment, cell, run, record, entries));
  }
  return result;
}

} // namespace

ExperimentFiles experiment_files(const py::dict& files) {
  ExperimentFiles result;
  for (const auto& [name, value] : files) {
    const auto key = py::str(name).cast<std::string>();
    const auto path = py::str(value).cast<std::string>();
    if (key == "dataset") {
      result.dataset = path;
    } else if (key == "language_cache") {
      result.language_cache = path;
    } else if (key == "vision_cache") {
      result.vision_cache = path;
    } else if (key == "tempering") {
      result.tempering = path;
    } else {
      throw py::key_error("files: unknown key '" + key + "' (dataset, language_cache, vision_cache, tempering)");
    }
  }
  return result;
}

std::uint64_t require_run(const Experiment& experiment, std::uint64_t run) {
  if (run >= experiment.scenario().runs) {
    throw py::index_error(fmt::format("run {} is outside the scenario's runs 0..{}", run, experiment.scenario().runs - 1));
  }
  return run;
}

py::dict record_dict(const Experiment& experiment, const MissionRecord& record) {
  return py::dict(py::arg("end") = std::string(mission_end_name(record.end)), py::arg("success") = record.success(),
                  py::arg("steps") = record.steps, py::arg("replans") = record.replans, py::arg("time") = record.time,
                  py::arg("path_length") = record.path_length, py::arg("final_vertex") = record.final_vertex,
                  py::arg("final_vertex_id") = experiment.graph().vertex(record.final_vertex).id);
}

void bind_scenarios(py::module_& module) {
  // dynamic_attr: the Python layer keeps the overrides and files a scenario was read with on it.
  py::class_<ScenarioHandle, std::shared_ptr<ScenarioHandle>>(module, "Scenario",
                                                              "A scenario read with the module's planners",
                                                              py::dynamic_attr())
      .def_property_readonly("file", [](const ScenarioHandle& s) { return s.file; })
      .def_property_readonly("name", [](const ScenarioHandle& s) { return s.experiment().scenario().name; })
      .def_property_readonly("text", [](const ScenarioHandle& s) { return s.experiment().scenario().text; },
                             "the TOML text read (with the overrides applied)")
      .def_property_readonly("seed", [](const ScenarioHandle& s) { return s.experiment().scenario().seed; })
      .def_property_readonly("runs", [](const ScenarioHandle& s) { return s.experiment().scenario().runs; })
      .def_property_readonly("taus", [](const ScenarioHandle& s) { return s.experiment().scenario().taus; })
      .def_property_readonly("baseline", [](const ScenarioHandle& s) { return s.experiment().scenario().baseline; })
      .def_property_readonly("planners",
                             [](const ScenarioHandle& s) {
                               std::vector<std::string> labels;
                               for (const PlannerSpec& spec : s.experiment().scenario().planners) {
                                 labels.push_back(spec.label);
                               }
                               return labels;
                             },
                             "the planner labels, in the scenario's order")
      .def_property_readonly("cells", [](const ScenarioHandle& s) { return cell_list(s.experiment()); },
                             "every (planner, planner_name, modality, tau) cell, in results order")
      .def_property_readonly("vision_source",
                             [](const ScenarioHandle& s) { return std::string(s.experiment().vision_source()); },
                             "'surrogate', 'import' or 'none'")
      .def_property_readonly("resolved", [](const ScenarioHandle& s) {
        return py::module_::import("json").attr("loads")(resolved_scenario_json(s.experiment().scenario()));
      }, "every setting with the defaults filled in")
      .def_property_readonly("graph",
                             [](const py::object& self) {
                               return graph_view(self.cast<const ScenarioHandle&>().experiment().graph(), nullptr, self);
                             })
      .def("replay", &replay, py::arg("planner"), py::arg("modality"), py::arg("tau"), py::arg("run"),
           py::arg("trace") = false,
           "replays one mission of the sweep (the same computation): its record, metrics and, with trace=True, the "
           "`hazsim run --json` document")
      .def("__repr__", [](const ScenarioHandle& s) {
        return fmt::format("<hazsim.Scenario '{}': {} cells × {} runs>", s.experiment().scenario().name,
                           s.experiment().cells().size(), s.experiment().scenario().runs);
      });
  module.def("_load_scenario", &load, py::arg("path"), py::arg("overrides"), py::arg("files"));
  module.def("_scenario_text", &scenario_text, py::arg("path"), py::arg("overrides"));
}

} // namespace hazsim::python
