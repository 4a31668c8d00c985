#include "hazsim/map/hop_distances.hpp"

#include <deque>

namespace hazsim {

std::vector<std::uint32_t> hop_distances(const Graph& graph, VertexIndex from, std::uint32_t limit, bool both_ways) {
  std::vector<std::uint32_t> distance(graph.vertex_count(), kFarAway);
  std::deque<VertexIndex> queue{from};
  distance[from] = 0;
  const auto visit = [&](VertexIndex v, VertexIndex w) {
    if (distance[w] == kFarAway) {
      distance[w] = distance[v] + 1;
      queue.push_back(w);
    }
  };
  while (!queue.empty()) {
    const VertexIndex v = queue.front();
    queue.pop_front();
    if (distance[v] >= limit) {
      continue;
    }
    for (ArcIndex a : graph.out_arcs(v)) {
      visit(v, graph.arc(a).target);
    }
    if (both_ways) {
      for (ArcIndex a : graph.in_arcs(v)) {
        visit(v, graph.arc(a).source);
      }
    }
  }
  return distance;
}

bool exit_reachable_avoiding(const Graph& graph, VertexIndex start, const std::vector<bool>& blocked) {
  return (graph.is_exit(start) && !blocked[start]) ||
         exit_reachable_along(graph, start, [&](ArcIndex a) { return !blocked[graph.arc(a).target]; });
}

bool exit_reachable_along(const Graph& graph, VertexIndex start, const std::function<bool(ArcIndex)>& open) {
  std::vector<bool> seen(graph.vertex_count(), false);
  std::deque<VertexIndex> queue{start};
  seen[start] = true;
  while (!queue.empty()) {
    const VertexIndex v = queue.front();
    queue.pop_front();
    for (ArcIndex a : graph.out_arcs(v)) {
      const VertexIndex w = graph.arc(a).target;
      if (seen[w] || !open(a)) {
        continue;
      }
      if (graph.is_exit(w)) {
        return true;
      }
      seen[w] = true;
      queue.push_back(w);
    }
  }
  return false;
}

} // namespace hazsim
