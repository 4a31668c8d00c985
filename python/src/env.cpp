// hazsim.Env: one mission stepped by hand, with Gymnasium's signatures (reset, step) but without
// needing Gymnasium. It drives the engine's MissionStepper, the loop the sweep's missions run, so
// run r stepped with a planner's choices is the sweep's run r of that planner, event for event.
//
// An episode is a run of one cell (modality, τ): the observations, beliefs and danger draws depend
// on the run, the modality and τ only, never on who chooses. reset(seed=k) plays run k (the seed
// picks the world, as the run index does in a sweep; any k, not only the scenario's runs); reset()
// plays the environment's run the first time and the next run after that, so a loop of resets
// without a seed meets a fresh world each episode, from a stream its first seed fixes.

#include "scenarios.hpp"
#include "views.hpp"

#include "hazsim/engine/mission_stepper.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <set>

namespace hazsim::python {
namespace {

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

class MissionEnv {
public:
  MissionEnv(std::shared_ptr<ScenarioHandle> scenario, const std::string& modality, int tau, std::uint64_t run,
             const std::optional<std::string>& planner)
      : scenario_(std::move(scenario)), cell_(find_env_cell(scenario_->experiment(), modality, tau, planner)),
        run_(run) {}

  py::tuple reset(const py::object& self, const std::optional<std::uint64_t>& seed, const py::object& options) {
    if (seed) {
      run_ = *seed;
    } else if (!options.is_none() && options.contains("run")) {
      run_ = options["run"].cast<std::uint64_t>();
    } else if (episodes_ > 0) {
      ++run_; // the next episode's world: the stream's next run
    }
    ++episodes_;
    end_leases();
    stepper_.reset();
    sample_world(experiment(), run_, world_);
    stepper_ = std::make_unique<MissionStepper>(experiment(), cell_, world_, workspace_);
    episode_lease_ = std::make_shared<Lease>("this MissionStart");
    query_ = stepper_->next_decision();
    step_lease_ = std::make_shared<Lease>("this query");
    return py::make_tuple(observation(), info(self));
  }

  py::tuple step(const py::object& self, const py::object& action) {
    if (!stepper_) {
      throw std::runtime_error("step() before reset()");
    }
    if (!query_) {
      throw std::runtime_error("the mission has ended; call reset() for another");
    }
    stepper_->choose(checked_action(action));
    step_lease_->end();
    query_ = stepper_->next_decision();
    step_lease_ = std::make_shared<Lease>("this query");
    const bool finished = stepper_->finished();
    const MissionEnd end = stepper_->record().end;
    const double reward = finished && end == MissionEnd::exit ? 1.0 : 0.0;
    return py::make_tuple(observation(), reward, finished && end != MissionEnd::step_cap,
                          finished && end == MissionEnd::step_cap, info(self));
  }

  py::object start(const py::object& self) const {
    return start_view(started().start(), episode_lease_, self);
  }
  py::object query(const py::object& self) const {
    return query_ ? query_view(*query_, step_lease_, self) : py::object(py::none());
  }
  std::vector<VertexIndex> actions() const {
    return query_ ? sorted_neighbours(experiment().graph(), query_->current, true) : std::vector<VertexIndex>();
  }
  std::uint64_t run() const { return run_; }
  py::dict cell() const {
    const Cell& cell = experiment().cells()[cell_];
    return py::dict(py::arg("planner") = experiment().scenario().planners[cell.planner].label,
                    py::arg("modality") = cell.modality.name(), py::arg("tau") = cell.tau);
  }
  py::object record() const {
    return stepper_ && stepper_->finished() ? py::object(record_dict(experiment(), stepper_->record()))
                                            : py::object(py::none());
  }

private:
  const Experiment& experiment() const { return scenario_->experiment(); }
  const MissionStepper& started() const {
    if (!stepper_) {
      throw std::runtime_error("no mission yet: call reset() first");
    }
    return *stepper_;
  }

  VertexIndex checked_action(const py::object& action) const {
    if (action.is_none()) {
      return kNoVertex;
    }
    const auto vertex = action.cast<std::int64_t>();
    if (vertex == static_cast<std::int64_t>(kNoVertex)) {
      return kNoVertex;
    }
    const std::vector<VertexIndex> allowed = actions();
    if (vertex < 0 || std::find(allowed.begin(), allowed.end(), static_cast<VertexIndex>(vertex)) == allowed.end()) {
      throw py::value_error(fmt::format("action {} is not an out-neighbour of vertex {} (its out-neighbours: {}; "
                                        "hazsim.NO_VERTEX gives up)",
                                        vertex, query_->current, fmt::join(allowed, ", ")));
    }
    return static_cast<VertexIndex>(vertex);
  }

  void end_leases() {
    if (episode_lease_) {
      episode_lease_->end();
    }
    if (step_lease_) {
      step_lease_->end();
    }
  }

  // What the team knows now: copies, so they stay valid after the next step.
  py::dict observation() const {
    py::list just_observed;
    for (VertexIndex v : stepper_->last_observed()) {
      just_observed.append(v);
    }
    return py::dict(py::arg("current") = stepper_->current(), py::arg("step") = stepper_->record().steps,
                    py::arg("beliefs") = beliefs_array(workspace_.belief),
                    py::arg("survival") = survival_array(workspace_.survival),
                    py::arg("observed") = observed_array(workspace_.observed),
                    py::arg("just_observed") = just_observed);
  }

  py::dict info(const py::object& self) const {
    const int danger = stepper_->last_danger();
    py::dict result(py::arg("run") = run_, py::arg("query") = query(self), py::arg("actions") = actions(),
                    py::arg("danger") = danger < 0 ? py::object(py::none()) : py::object(py::int_(danger)));
    if (stepper_->finished()) {
      result["end"] = std::string(mission_end_name(stepper_->record().end));
      result["record"] = record();
    }
    return result;
  }

  std::shared_ptr<ScenarioHandle> scenario_;
  std::size_t cell_;
  std::uint64_t run_;
  std::uint64_t episodes_ = 0; // resets so far: the first without a seed plays run_ itself
  World world_;
  MissionWorkspace workspace_;
  std::unique_ptr<MissionStepper> stepper_;
  const PlanningQuery* query_ = nullptr;
  std::shared_ptr<Lease> episode_lease_, step_lease_;
};

} // namespace

void bind_env(py::module_& module) {
  py::class_<MissionEnv>(module, "Env",
                         "One mission of a scenario stepped by hand, with Gymnasium's reset/step signatures")
      .def(py::init<std::shared_ptr<ScenarioHandle>, const std::string&, int, std::uint64_t,
                    const std::optional<std::string>&>(),
           py::arg("scenario"), py::kw_only(), py::arg("modality"), py::arg("tau"), py::arg("run") = 0,
           py::arg("planner") = py::none())
      .def("reset",
           [](const py::object& self, std::optional<std::uint64_t> seed, const py::object& options) {
             return self.cast<MissionEnv&>().reset(self, seed, options);
           },
           py::kw_only(), py::arg("seed") = py::none(), py::arg("options") = py::none(),
           "starts the mission of run `seed` (any run, not only the scenario's; without a seed: the environment's "
           "run at the first reset, the next run at every later one): (observation, info)")
      .def("step",
           [](const py::object& self, const py::object& action) { return self.cast<MissionEnv&>().step(self, action); },
           py::arg("action"),
           "walks to `action`, an out-neighbour of the current vertex (None or NO_VERTEX: give up), and runs the "
           "mission to the next decision: (observation, reward, terminated, truncated, info)")
      .def_property_readonly("start", [](const py::object& self) { return self.cast<const MissionEnv&>().start(self); },
                             "the mission's MissionStart (for a planner's begin_mission), valid until the next reset")
      .def_property_readonly("query", [](const py::object& self) { return self.cast<const MissionEnv&>().query(self); },
                             "the pending decision's Query (for a planner's next_vertex), valid until the next step")
      .def("actions", &MissionEnv::actions, "the out-neighbours of where the team stands (none once ended)")
      .def_property_readonly("run", &MissionEnv::run)
      .def_property_readonly("cell", &MissionEnv::cell)
      .def_property_readonly("record", &MissionEnv::record, "the mission's record once it has ended, else None");
}

} // namespace hazsim::python
