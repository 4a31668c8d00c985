#pragma once
// One mission of a stepped environment: the world of its run, the team's workspace, the engine's
// MissionStepper and the pending question. hazsim.Env steps one, hazsim.VectorEnv n side by side;
// both write what the team knows straight into numpy buffers through ObservationBuffers.

#include "bindings.hpp"

#include "hazsim/engine/mission_stepper.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <pybind11/numpy.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace hazsim::python {

//! Where one mission's observation goes: `current` and `step` one value each, `beliefs` V × 5,
//! `survival` V, `observed` and `just_observed` V flags (0/1, the MultiBinary spaces' int8).
struct ObservationBuffers {
  std::int64_t* current;
  std::int64_t* step;
  double* beliefs;
  double* survival;
  std::int8_t* observed;
  std::int8_t* just_observed;
};

//! The numpy arrays of an observation (the keys of hazsim.Env's observation space): of one mission,
//! or, with `batch`, of that many missions along a leading axis (hazsim.VectorEnv's).
class ObservationArrays {
public:
  ObservationArrays(std::size_t vertices, std::optional<std::size_t> batch = std::nullopt);
  //! Where mission i's observation goes (i = 0 without a batch).
  ObservationBuffers mission(std::size_t i);
  py::dict dict() const;

private:
  std::size_t vertices_;
  py::array_t<std::int64_t> current_, step_;
  py::array_t<double> beliefs_, survival_;
  py::array_t<std::int8_t> observed_, just_observed_;
};

class MissionSlot {
public:
  //! Starts run `run` of `cell` and runs it to its first decision.
  void start(const Experiment& experiment, std::size_t cell, std::uint64_t run);
  bool started() const { return stepper_ != nullptr; }
  bool finished() const { return stepper_ && stepper_->finished(); }
  std::uint64_t run() const { return run_; }
  //! The pending question; nullptr before start() and once the mission has ended.
  const PlanningQuery* query() const { return query_; }
  const MissionStepper& stepper() const { return *stepper_; }

  //! The actions now: the out-neighbours of where the team stands, less those it knows are
  //! closed (choosing one would be a PlannerError), in increasing index; none once ended.
  std::vector<VertexIndex> actions() const;
  //! 1 at every action, 0 elsewhere (V flags).
  void write_action_mask(std::int8_t* mask) const;
  //! Whether `action`, as Python gives it, may be chosen now: an action, or kNoVertex (give up).
  bool allows(std::int64_t action) const;
  //! Walks to `action` (one that allows() accepts) and runs to the next decision.
  void choose(std::int64_t action);
  void write_observation(const ObservationBuffers& out) const;

private:
  std::uint64_t run_ = 0;
  World world_;
  MissionWorkspace workspace_;
  std::unique_ptr<MissionStepper> stepper_;
  const PlanningQuery* query_ = nullptr;
};

} // namespace hazsim::python
