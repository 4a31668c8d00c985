// The C++ half of hazsim.VectorEnv (python/hazsim/vector.py): n missions of one cell stepped in one
// call, each written straight into the batch's numpy arrays. Mission i plays runs r_i, r_i + n,
// r_i + 2n, …: a finished mission starts its next run at the next step (Gymnasium's "next step"
// autoreset), so the n missions never meet the same world twice.

#include "env_cells.hpp"
#include "mission_slot.hpp"
#include "scenarios.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <optional>

namespace hazsim::python {
namespace {

class VectorMissions {
public:
  VectorMissions(std::shared_ptr<ScenarioHandle> scenario, const std::string& modality, int tau,
                 const std::optional<std::string>& planner, std::size_t count)
      : scenario_(std::move(scenario)), cell_(find_env_cell(scenario_->experiment(), modality, tau, planner)),
        slots_(count), vertices_(scenario_->experiment().graph().vertex_count()) {
    if (count == 0) {
      throw py::value_error("a VectorEnv needs at least one mission (num_envs ≥ 1)");
    }
  }

  //! Starts mission i at run runs[i]: (observation, info) of the batch.
  py::tuple reset(const std::vector<std::uint64_t>& runs) {
    if (runs.size() != slots_.size()) {
      throw py::value_error("reset: one run per mission");
    }
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      slots_[i].start(experiment(), cell_, runs[i]);
    }
    Batch batch(slots_.size(), vertices_);
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      batch.write(i, slots_[i], vertices_);
    }
    return py::make_tuple(batch.observations.dict(), batch.info());
  }

  //! One step of every mission: (observation, reward, terminated, truncated, info). A mission that
  //! ended at the previous step starts its next run instead, whatever its action.
  py::tuple step(const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& actions) {
    if (actions.ndim() != 1 || static_cast<std::size_t>(actions.shape(0)) != slots_.size()) {
      throw py::value_error("step: one action per mission, a 1-d array of num_envs integers");
    }
    if (!started()) {
      throw std::runtime_error("step() before reset()");
    }
    Batch batch(slots_.size(), vertices_);
    const std::int64_t* action = actions.data();
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      MissionSlot& slot = slots_[i];
      if (slot.finished()) {
        slot.start(experiment(), cell_, slot.run() + slots_.size());
      } else if (slot.allows(action[i])) {
        slot.choose(action[i]);
        if (slot.finished()) {
          const MissionEnd end = slot.stepper().record().end;
          batch.reward.mutable_data()[i] = end == MissionEnd::exit ? 1.0 : 0.0;
          batch.terminated.mutable_data()[i] = end != MissionEnd::step_cap;
          batch.truncated.mutable_data()[i] = end == MissionEnd::step_cap;
        }
      } else {
        batch.refused.mutable_data()[i] = true;
      }
      batch.write(i, slot, vertices_);
    }
    return py::make_tuple(batch.observations.dict(), batch.reward, batch.terminated, batch.truncated, batch.info());
  }

  std::size_t count() const { return slots_.size(); }
  bool started() const { return slots_.front().started(); }
  std::vector<std::uint64_t> runs() const {
    std::vector<std::uint64_t> runs;
    for (const MissionSlot& slot : slots_) {
      runs.push_back(slot.run());
    }
    return runs;
  }
  std::size_t vertex_count() const { return vertices_; }
  std::uint64_t step_cap() const { return experiment().scenario().step_cap; }
  py::dict cell() const { return cell_dict(experiment(), cell_); }

private:
  // Every array of one step's outputs, written mission by mission.
  struct Batch {
    Batch(std::size_t n, std::size_t vertices)
        : observations(vertices, n), action_mask({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(vertices)}),
          run(static_cast<py::ssize_t>(n)), danger(static_cast<py::ssize_t>(n)), reward(static_cast<py::ssize_t>(n)),
          terminated(static_cast<py::ssize_t>(n)), truncated(static_cast<py::ssize_t>(n)),
          refused(static_cast<py::ssize_t>(n)) {
      std::fill_n(reward.mutable_data(), n, 0.0);
      std::fill_n(terminated.mutable_data(), n, false);
      std::fill_n(truncated.mutable_data(), n, false);
      std::fill_n(refused.mutable_data(), n, false);
    }

    void write(std::size_t i, const MissionSlot& slot, std::size_t vertices) {
      slot.write_observation(observations.mission(i));
      slot.write_action_mask(action_mask.mutable_data() + i * vertices);
      run.mutable_data()[i] = static_cast<std::int64_t>(slot.run());
      danger.mutable_data()[i] = slot.stepper().last_danger();
    }

    py::dict info() const {
      return py::dict(py::arg("run") = run, py::arg("action_mask") = action_mask, py::arg("danger") = danger,
                      py::arg("refused") = refused);
    }

    ObservationArrays observations;
    py::array_t<std::int8_t> action_mask;
    py::array_t<std::int64_t> run, danger;
    py::array_t<double> reward;
    py::array_t<bool> terminated, truncated, refused;
  };

  const Experiment& experiment() const { return scenario_->experiment(); }

  std::shared_ptr<ScenarioHandle> scenario_;
  std::size_t cell_;
  std::vector<MissionSlot> slots_;
  std::size_t vertices_;
};

} // namespace

void bind_vector_env(py::module_& module) {
  py::class_<VectorMissions>(module, "_VectorEnv", "The C++ half of hazsim.VectorEnv: n missions stepped in one call")
      .def(py::init<std::shared_ptr<ScenarioHandle>, const std::string&, int, const std::optional<std::string>&,
                    std::size_t>(),
           py::arg("scenario"), py::arg("modality"), py::arg("tau"), py::arg("planner"), py::arg("count"))
      .def("reset", &VectorMissions::reset, py::arg("runs"))
      .def("step", &VectorMissions::step, py::arg("actions"))
      .def_property_readonly("count", &VectorMissions::count)
      .def_property_readonly("started", &VectorMissions::started, "whether reset() has started the missions")
      .def_property_readonly("runs", &VectorMissions::runs, "each mission's run now")
      .def_property_readonly("vertex_count", &VectorMissions::vertex_count)
      .def_property_readonly("step_cap", &VectorMissions::step_cap)
      .def_property_readonly("cell", &VectorMissions::cell);
}

} // namespace hazsim::python
