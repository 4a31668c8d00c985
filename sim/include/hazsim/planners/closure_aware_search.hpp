#pragma once
//! \file closure_aware_search.hpp
//! The multi-exit search of path_search.hpp on entry costs per vertex, around what the team knows
//! has closed (PlanningQuery::closed, closed_arcs): a known-closed vertex cannot be entered and a
//! known-closed link cannot be walked, so their arcs cost +∞. Without known closures it is exactly
//! TargetSearch::run_vertex_costs, so planners use it everywhere they search.

#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/planner.hpp"

#include <span>
#include <vector>

namespace hazsim {

//! Whether the query says some vertex or link is known to be closed.
bool knows_closures(const PlanningQuery& query);
//! Whether the team knows it cannot walk arc a (its link or its target closed).
bool known_shut(const PlanningQuery& query, ArcIndex a);

class ClosureAwareSearch {
public:
  //! Least costs to an exit where entering w costs entry_cost[w], around the query's known closures.
  void run(const PlanningQuery& query, std::span<const double> entry_cost);
  //! The best out-neighbour of v for the last run (ties as TargetSearch), kNoVertex if none.
  VertexIndex best_successor(const Graph& graph, std::span<const double> entry_cost, VertexIndex v) const;
  //! The cost of walking arc a in the last run (+∞ when it is known shut).
  double arc_cost(const Graph& graph, std::span<const double> entry_cost, ArcIndex a) const;
  const TargetSearch& search() const { return search_; }

private:
  TargetSearch search_;
  std::vector<double> arc_cost_;
  bool around_closures_ = false;
};

} // namespace hazsim
