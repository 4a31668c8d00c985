#pragma once
//! \file hop_distances.hpp
//! Distances in arcs from one vertex, by breadth-first search, up to a limit: the balls that a
//! study's hazard blobs cover and the regions a decision point blocks.

#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace hazsim {

//! Beyond the limit, or unreachable.
inline constexpr std::uint32_t kFarAway = std::numeric_limits<std::uint32_t>::max();

//! Arcs from `from` to every vertex, kFarAway beyond `limit`. With `both_ways`, arcs are also
//! walked backwards (a link is near whichever way it is written), which on an undirected map
//! changes nothing.
std::vector<std::uint32_t> hop_distances(const Graph& graph, VertexIndex from, std::uint32_t limit, bool both_ways);

//! Whether some exit can be reached from `start` along arcs without entering a `blocked` vertex
//! (the start itself may be blocked).
bool exit_reachable_avoiding(const Graph& graph, VertexIndex start, const std::vector<bool>& blocked);

//! Whether some exit other than `start` can be entered from it along the arcs a with open(a) (the
//! arcs a team may still walk: those of closed links and into closed vertices are not open).
bool exit_reachable_along(const Graph& graph, VertexIndex start, const std::function<bool(ArcIndex)>& open);

} // namespace hazsim
