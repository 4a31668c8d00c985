#pragma once
//! \file decision_timing.hpp
//! How long a cell's planner takes to decide: runs 0 … runs − 1 of the cell simulated one after
//! the other on this thread with one planner instance (as a sweep thread does), the wall-clock
//! time of every next_vertex call summed. Planners that keep work between missions (a shared
//! first search) are timed in that steady state, like a sweep. Wall-clock figures vary with the
//! machine and its load: they are reported beside results, never stored in results.h5.

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <cstdint>

namespace hazsim {

struct DecisionTiming {
  std::uint64_t missions = 0;
  std::uint64_t decisions = 0; //!< next_vertex calls
  double seconds = 0;          //!< their wall-clock time in all
  double microseconds_per_decision() const { return decisions == 0 ? 0.0 : 1e6 * seconds / static_cast<double>(decisions); }
};

//! Times the planner of `cell` over its first `runs` runs (at most the experiment's).
DecisionTiming time_decisions(const Experiment& experiment, const PlannerRegistry& registry, std::size_t cell,
                              std::uint64_t runs);

} // namespace hazsim
