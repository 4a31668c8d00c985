// The C++ half of hazsim.Env (python/hazsim/environment.py): one mission of a cell stepped by hand.
// It drives the engine's MissionStepper, the loop the sweep's missions run, so run r stepped with
// a planner's choices is the sweep's run r of that planner, event for event. The Gymnasium
// contract (spaces, seeding, the stream of runs, rendering) lives in the Python half.

#include "env_cells.hpp"
#include "mission_slot.hpp"
#include "scenarios.hpp"
#include "views.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <optional>

namespace hazsim::python {
namespace {

class MissionEnv {
public:
  MissionEnv(std::shared_ptr<ScenarioHandle> scenario, const std::string& modality, int tau,
             const std::optional<std::string>& planner)
      : scenario_(std::move(scenario)), cell_(find_env_cell(scenario_->experiment(), modality, tau, planner)) {}

  void start(std::uint64_t run) {
    end_leases();
    slot_.start(experiment(), cell_, run);
    episode_lease_ = std::make_shared<Lease>("this MissionStart");
    step_lease_ = std::make_shared<Lease>("this query");
  }

  //! Walks to `action`; a vertex that is not an action now is refused, and the message says why
  //! (the mission is left as it was). kNoVertex gives up.
  std::optional<std::string> step(std::int64_t action) {
    const MissionSlot& slot = started();
    if (!slot.query()) {
      throw std::runtime_error("the mission has ended; call reset() for another");
    }
    if (!slot.allows(action)) {
      return refusal(action, slot.actions());
    }
    slot_.choose(action);
    step_lease_->end();
    step_lease_ = std::make_shared<Lease>("this query");
    return std::nullopt;
  }

  py::dict observation() const {
    ObservationArrays arrays(experiment().graph().vertex_count());
    started().write_observation(arrays.mission(0));
    return arrays.dict();
  }

  py::array_t<std::int8_t> action_mask() const {
    py::array_t<std::int8_t> mask(static_cast<py::ssize_t>(experiment().graph().vertex_count()));
    if (slot_.started()) {
      slot_.write_action_mask(mask.mutable_data());
    } else {
      std::fill_n(mask.mutable_data(), mask.size(), std::int8_t{0});
    }
    return mask;
  }

  std::vector<VertexIndex> actions() const { return slot_.actions(); }
  bool finished() const { return slot_.finished(); }
  std::uint64_t run() const { return slot_.run(); }
  py::object danger() const {
    const int danger = started().stepper().last_danger();
    return danger < 0 ? py::object(py::none()) : py::object(py::int_(danger));
  }
  py::object end() const {
    return slot_.finished() ? py::object(py::str(std::string(mission_end_name(slot_.stepper().record().end))))
                            : py::object(py::none());
  }
  py::object record() const {
    return slot_.finished() ? py::object(record_dict(experiment(), slot_.stepper().record())) : py::object(py::none());
  }
  py::object start_view_of(const py::object& self) const {
    return start_view(started().stepper().start(), episode_lease_, self);
  }
  py::object query_view_of(const py::object& self) const {
    return slot_.query() ? query_view(*slot_.query(), step_lease_, self) : py::object(py::none());
  }
  py::dict cell() const { return cell_dict(experiment(), cell_); }
  std::size_t vertex_count() const { return experiment().graph().vertex_count(); }
  std::uint64_t step_cap() const { return experiment().scenario().step_cap; }

private:
  const Experiment& experiment() const { return scenario_->experiment(); }
  const MissionSlot& started() const {
    if (!slot_.started()) {
      throw std::runtime_error("no mission yet: call reset() first");
    }
    return slot_;
  }

  std::string refusal(std::int64_t action, const std::vector<VertexIndex>& allowed) const {
    const Graph& graph = experiment().graph();
    const auto name = [&](std::int64_t v) {
      return v >= 0 && static_cast<std::size_t>(v) < graph.vertex_count()
                 ? fmt::format("{} ('{}')", v, graph.vertex(static_cast<VertexIndex>(v)).id)
                 : fmt::format("{}", v);
    };
    std::vector<std::string> named;
    for (VertexIndex w : allowed) {
      named.push_back(name(w));
    }
    const VertexIndex current = slot_.query()->current;
    return fmt::format("action {} is not an action at vertex {}: the actions are the out-neighbours the team does "
                       "not know are closed ({}); hazsim.NO_VERTEX gives up",
                       name(action), name(current), named.empty() ? "none" : fmt::format("{}", fmt::join(named, ", ")));
  }

  void end_leases() {
    for (const std::shared_ptr<Lease>& lease : {episode_lease_, step_lease_}) {
      if (lease) {
        lease->end();
      }
    }
  }

  std::shared_ptr<ScenarioHandle> scenario_;
  std::size_t cell_;
  MissionSlot slot_;
  std::shared_ptr<Lease> episode_lease_, step_lease_;
};

} // namespace

void bind_env(py::module_& module) {
  py::class_<MissionEnv>(module, "_MissionEnv", "The C++ half of hazsim.Env: one mission stepped by hand")
      .def(py::init<std::shared_ptr<ScenarioHandle>, const std::string&, int, const std::optional<std::string>&>(),
           py::arg("scenario"), py::arg("modality"), py::arg("tau"), py::arg("planner"))
      .def("start", &MissionEnv::start, py::arg("run"), "starts run `run` and runs it to its first decision")
      .def("step", &MissionEnv::step, py::arg("action"),
           "walks to `action` (NO_VERTEX gives up) and runs to the next decision; None, or why it was refused")
      .def("observation", &MissionEnv::observation)
      .def("action_mask", &MissionEnv::action_mask)
      .def("actions", &MissionEnv::actions)
      .def_property_readonly("finished", &MissionEnv::finished)
      .def_property_readonly("run", &MissionEnv::run)
      .def_property_readonly("danger", &MissionEnv::danger)
      .def_property_readonly("end", &MissionEnv::end)
      .def_property_readonly("record", &MissionEnv::record)
      .def("start_view", [](const py::object& self) { return self.cast<const MissionEnv&>().start_view_of(self); })
      .def("query_view", [](const py::object& self) { return self.cast<const MissionEnv&>().query_view_of(self); })
      .def_property_readonly("cell", &MissionEnv::cell)
      .def_property_readonly("vertex_count", &MissionEnv::vertex_count)
      .def_property_readonly("step_cap", &MissionEnv::step_cap);
}

} // namespace hazsim::python
