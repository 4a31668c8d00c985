#pragma once
// Whether an exit can be reached from a vertex along the arcs a predicate lets through: the tests'
// own breadth-first search around closures, independent of the engine's (engine/mission_closures).
// Header-only.

#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <vector>

namespace hazsim::testing {

//! An exit is reachable from `from` along arcs a with open(a) (the start itself may be closed: the
//! team stands in it).
template <class ArcOpen> bool exit_reachable_along(const Graph& graph, VertexIndex from, ArcOpen&& open) {
  std::vector<std::uint8_t> seen(graph.vertex_count(), 0);
  std::vector<VertexIndex> queue{from};
  seen[from] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    for (const ArcIndex a : graph.out_arcs(queue[head])) {
      const VertexIndex w = graph.arc(a).target;
      if (seen[w] || !open(a)) {
        continue;
      }
      if (graph.is_exit(w)) {
        return true;
      }
      seen[w] = 1;
      queue.push_back(w);
    }
  }
  return false;
}

} // namespace hazsim::testing
