#pragma once
//! \file planner.hpp
//! The planner interface (after OMPL: one small class behind a base interface, found by name in
//! planner_registry.hpp). At every vertex the mission asks its planner for the next vertex, given
//! what the team believes; the planner never sees the true danger. See docs/writing-a-planner.md.

#include "hazsim/core/danger.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/core/rng.hpp"

#include <cstdint>
#include <span>

namespace hazsim {

//! What a planner is told when a mission starts.
struct MissionStart {
  const Graph& graph;
  VertexIndex start;
  int tau;                              //!< the tolerated danger level τ
  std::span<const VertexIndex> exits;   //!< increasing index order
};

//! Everything a planner may look at when it chooses the next vertex.
struct PlanningQuery {
  const Graph& graph;
  VertexIndex current;                  //!< where the team is
  std::span<const DangerPmf> beliefs;   //!< b_j for every vertex (uniform where nothing is known)
  std::span<const double> survival;     //!< ŝ_j = Σ_{d≤τ} b_j(d) for every vertex
  std::uint64_t belief_revision;        //!< changes whenever some belief changes (a cache key)
  int tau;
  std::span<const VertexIndex> exits;
  std::uint64_t step;                   //!< arcs walked so far in this mission
  RandomStream& random;                 //!< the planner's own stream, keyed by (run, step)
};

//! A planning policy. One instance serves one thread: it may keep work arrays and caches, but it
//! must not share mutable state with other instances (they run concurrently).
class Planner {
public:
  virtual ~Planner() = default;
  //! Called before each mission; a planner that remembers things between steps resets them here.
  virtual void begin_mission(const MissionStart& start) { (void)start; }
  //! The next vertex: an out-neighbour of `query.current`, or kNoVertex when the planner sees no
  //! way to an exit (the mission then ends as "stranded"). Anything else is a PlannerError.
  virtual VertexIndex next_vertex(const PlanningQuery& query) = 0;
};

//! A planner broke its contract (e.g. returned a vertex that is not a neighbour). The message
//! names the planner; the CLI reports it as one line with exit status 2.
class PlannerError : public UsageError {
public:
  using UsageError::UsageError;
};

} // namespace hazsim
