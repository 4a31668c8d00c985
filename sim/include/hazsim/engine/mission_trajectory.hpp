#pragma once
//! \file mission_trajectory.hpp
//! The oracle's knowledge of a run's future (planner.hpp, HazardTrajectory): from the run's hazard
//! timeline, what each vertex shows at any time of the mission and when what closes. Built per
//! mission for the oracle modality only, in O(changes + |V|).

#include "hazsim/planners/planner.hpp"

#include <cstdint>
#include <vector>

namespace hazsim {

class Experiment;
struct World;

class MissionTrajectory final : public HazardTrajectory {
public:
  MissionTrajectory(const Experiment& experiment, const World& world, int tau);

  double survival(VertexIndex v, double time) const override;
  double vertex_closes_at(VertexIndex v) const override { return vertex_closes_[v]; }
  double arc_closes_at(ArcIndex a) const override { return arc_closes_[a]; }

private:
  struct Shown {
    double from;    // seconds
    double survival; // of the image shown from then on
  };
  std::vector<std::uint32_t> begin_; // per vertex, plus one past the end, into shown_
  std::vector<Shown> shown_;         // per vertex by time, its time-0 image first
  std::vector<double> vertex_closes_;
  std::vector<double> arc_closes_;
};

} // namespace hazsim
