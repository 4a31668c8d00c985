#pragma once
//! \file ignition_spread.hpp
//! The ignition-spread hazard of one run (hazard_spec.hpp): stochastic spread of fire between
//! compartments (Ling & Williamson 1985; Platt, Elms & Buchanan 1994). The ignition vertices burn
//! from time 0; a burning vertex ignites each neighbour (a link either way) after a delay drawn per
//! direction, so a vertex ignites at the earliest time any burning neighbour reaches it — the
//! shortest-path time over the delays from the ignitions (first-passage percolation). Once burning,
//! a vertex's level is the growth schedule's level for the time since its ignition, but never less
//! than its level at the start (a fire does not make a flooded room safer). Draws come from
//! streams keyed by (run, from, to) and (run), never by cell or thread.

#include "hazsim/hazard/hazard_spec.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/map/undirected_adjacency.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace hazsim {

inline constexpr double kNeverIgnites = std::numeric_limits<double>::infinity();

//! One run's draws and the ignition times they give.
struct IgnitionSpreadDraws {
  std::vector<VertexIndex> ignitions; //!< the vertices burning at time 0, in increasing index
  std::vector<double> delay;          //!< per neighbour slot of the adjacency: from its vertex to the neighbour, seconds
  std::vector<double> ignition;       //!< per vertex: when it ignites (kNeverIgnites: never)
};

//! The draws of `run`. The ignitions are the spec's list, or `ignition_count` vertices of
//! `ignition_pool` (the ignition segment's vertices) drawn without replacement. The delay from v
//! to a neighbour u takes the parameters of their segment, or across two segments those of the one
//! that spreads more slowly over that link (the larger mean delay; a tie: the lower segment), as a
//! boundary is as tight as its tighter side.
IgnitionSpreadDraws draw_ignition_spread(const HazardSpec& spec, const Graph& graph, const UndirectedAdjacency& adjacency,
                                         std::span<const std::uint32_t> segment_of_vertex,
                                         std::span<const VertexIndex> ignition_pool, std::uint64_t seed,
                                         std::uint64_t run);

//! Every level change of the run after time 0 and up to `until`, by time then vertex, and each
//! vertex's level at time 0 (its start level, raised by the schedule where it ignites at 0).
std::vector<LevelChange> ignition_spread_changes(const IgnitionSpreadSpec& spec, const IgnitionSpreadDraws& draws,
                                                 std::span<int> levels, double until);

} // namespace hazsim
