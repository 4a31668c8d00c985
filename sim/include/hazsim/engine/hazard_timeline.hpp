#pragma once
//! \file hazard_timeline.hpp
//! One run's evolving hazard as the team meets it (docs/semantics.md §3.7): every level change of
//! every vertex, with the image the vertex shows from then on, in time order. It is computed once
//! per run, when the run's world is drawn, and every cell of the run meets the same one: run r is
//! the same fire under every planner and modality.

#include "hazsim/hazard/ignition_spread.hpp"
#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class Experiment;
struct Scenario;
struct World;

struct HazardChange {
  double time = 0;
  VertexIndex vertex = 0;
  int level = 0;             //!< the vertex's level from `time` on
  std::uint32_t image = 0;   //!< the pool image it shows from `time` on, of ground truth `level`
  std::uint32_t version = 0; //!< 1 at the vertex's first change, 2 at its second, …
};

//! A closure of the scenario (HazardSpec::closures[closure]) taking effect at `time`.
struct ClosureEvent {
  double time = 0;
  std::uint32_t closure = 0;
};

//! The changes, grouped by time: a group is every change at one hazard step.
struct HazardTimeline {
  std::vector<HazardChange> changes;      //!< by time, then by vertex
  std::vector<std::uint32_t> group_begin; //!< where each group starts in `changes`
  //! The closures that happen in this run, by time then by their order in the file (a level
  //! threshold its vertex never reaches closes nothing).
  std::vector<ClosureEvent> closures;

  std::size_t groups() const { return group_begin.size(); }
  std::span<const HazardChange> group(std::size_t k) const;
  double group_time(std::size_t k) const { return changes[group_begin[k]].time; }
  void clear() {
    changes.clear();
    group_begin.clear();
    closures.clear();
  }
};

//! The ignition-spread draws of `run` under `hazard` on the scenario's map: the ignitions (from the
//! ignition segment's vertices when they are drawn), the delays and the ignition times. Used by the
//! timeline and by `hazsim hazard`, which loads the scenario under the static model.
IgnitionSpreadDraws draw_run_ignition_spread(const Scenario& scenario, const HazardSpec& hazard,
                                             const UndirectedAdjacency& adjacency, std::uint64_t run);

//! Computes world.hazard for world.run, from world's images at the start, up to the experiment's
//! hazard horizon. A vertex whose level at time 0 its drawn image does not show (a segment's
//! `initial`, or an ignition burning from time 0) is given an image of that level at time 0
//! (World::set_image), so that what a vertex shows always has the ground truth of its hazard
//! level. The run's closures are timed from the same levels. Nothing happens under the static
//! hazard without closures.
void sample_hazard(const Experiment& experiment, World& world);

} // namespace hazsim
