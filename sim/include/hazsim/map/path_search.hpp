#pragma once
//! \file path_search.hpp
//! Multi-target shortest paths: one Dijkstra search from all exits at once over the reversed
//! graph gives, for every vertex, the least cost of reaching *any* exit — the safest path of the
//! risk-aware planner (costs −log ŝ) and the shortest path of the baseline (hops or lengths).
//!
//! Costs are compared lexicographically as (cost, arcs): among equally cheap paths the one with
//! fewer arcs wins, and a remaining tie goes to the successor with the lower vertex index. This
//! makes every choice deterministic, including when all costs are zero (τ = 5, ŝ = 1 everywhere).
//! The search object owns its work arrays and reuses them, so a replan allocates nothing. Costs must
//! be non-negative (a negative cycle would never settle).

#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace hazsim {

//! Unreachable cost.
inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

class TargetSearch {
public:
  //! Costs to go where entering vertex w costs `entry_cost[w]` (per vertex, ≥ 0).
  void run_vertex_costs(const Graph& graph, std::span<const double> entry_cost, std::span<const VertexIndex> targets);
  //! Costs to go where walking arc a costs `arc_cost[a]` (per arc, ≥ 0).
  void run_arc_costs(const Graph& graph, std::span<const double> arc_cost, std::span<const VertexIndex> targets);

  //! Least cost from v to a target (0 at a target; kUnreachable when none can be reached).
  double cost(VertexIndex v) const { return cost_[v]; }
  //! Arcs on that least-cost path (ties: fewest arcs).
  std::uint32_t arcs(VertexIndex v) const { return arcs_[v]; }
  //! The target that path ends at: v itself at a target, else the target of v's best successor
  //! (the tie rule below), so following best successors from v ends there; kNoVertex when none is
  //! reachable. (This rule, unlike "the first found", is reproduced by incremental_target_search.hpp.)
  VertexIndex target(VertexIndex v) const { return target_[v]; }

  //! The successor of v on its best path: the out-neighbour w minimising (cost of entering w +
  //! cost(w), 1 + arcs(w)), ties to the lower index; kNoVertex when no target is reachable.
  //! Uses the costs of the last run (the same kind of costs must be passed).
  VertexIndex best_successor_vertex_costs(const Graph& graph, std::span<const double> entry_cost, VertexIndex v) const;
  VertexIndex best_successor_arc_costs(const Graph& graph, std::span<const double> arc_cost, VertexIndex v) const;

private:
  template <class ArcCost> void run(const Graph& graph, ArcCost&& arc_cost, std::span<const VertexIndex> targets);
  template <class ArcCost> VertexIndex best_successor(const Graph& graph, ArcCost&& arc_cost, VertexIndex v) const;

  struct Entry {
    double cost;
    std::uint32_t arcs;
    VertexIndex vertex;
  };
  std::vector<double> cost_;
  std::vector<std::uint32_t> arcs_;
  std::vector<VertexIndex> target_;
  std::vector<VertexIndex> successor_; // the best successor, the lowest index among equals
  std::vector<Entry> heap_;
};

} // namespace hazsim
