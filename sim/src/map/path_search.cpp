#include "hazsim/map/path_search.hpp"

#include <algorithm>

namespace hazsim {
namespace {
constexpr std::uint32_t kNoArcs = std::numeric_limits<std::uint32_t>::max();

// Lexicographic (cost, arcs) order; the vertex index only fixes the heap's order of equal labels.
struct Later {
  template <class Entry> bool operator()(const Entry& a, const Entry& b) const {
    if (a.cost != b.cost) {
      return a.cost > b.cost;
    }
    if (a.arcs != b.arcs) {
      return a.arcs > b.arcs;
    }
    return a.vertex > b.vertex;
  }
};

bool better(double cost, std::uint32_t arcs, double best_cost, std::uint32_t best_arcs) {
  return cost < best_cost || (cost == best_cost && arcs < best_arcs);
}
} // namespace

template <class ArcCost>
void TargetSearch::run(const Graph& graph, ArcCost&& arc_cost, std::span<const VertexIndex> targets) {
  const std::size_t n = graph.vertex_count();
  cost_.assign(n, kUnreachable);
  arcs_.assign(n, kNoArcs);
  target_.assign(n, kNoVertex);
  successor_.assign(n, kNoVertex);
  heap_.clear();
  for (VertexIndex target : targets) {
    cost_[target] = 0;
    arcs_[target] = 0;
    target_[target] = target;
    heap_.push_back(Entry{0, 0, target});
  }
  std::make_heap(heap_.begin(), heap_.end(), Later{});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    const Entry top = heap_.back();
    heap_.pop_back();
    if (top.cost != cost_[top.vertex] || top.arcs != arcs_[top.vertex]) {
      continue; // a stale entry: the vertex was settled with a better label
    }
    // Every way out of top.vertex as good as its label came from a vertex settled before it, so
    // its best successor, and that one's target, are final now.
    if (successor_[top.vertex] != kNoVertex) {
      target_[top.vertex] = target_[successor_[top.vertex]];
    }
    // Every arc u → top.vertex of the original graph extends a path from u.
    for (ArcIndex a : graph.in_arcs(top.vertex)) {
      const VertexIndex u = graph.arc(a).source;
      const double candidate = top.cost + arc_cost(a);
      const std::uint32_t candidate_arcs = top.arcs + 1;
      if (candidate == kUnreachable) {
        continue; // an arc that cannot be walked (a closure's infinite cost)
      }
      if (better(candidate, candidate_arcs, cost_[u], arcs_[u])) {
        cost_[u] = candidate;
        arcs_[u] = candidate_arcs;
        successor_[u] = top.vertex;
        heap_.push_back(Entry{candidate, candidate_arcs, u});
        std::push_heap(heap_.begin(), heap_.end(), Later{});
      } else if (candidate == cost_[u] && candidate_arcs == arcs_[u] && top.vertex < successor_[u]) {
        successor_[u] = top.vertex; // an equally good way: ties go to the lower index
      }
    }
  }
}

template <class ArcCost>
VertexIndex TargetSearch::best_successor(const Graph& graph, ArcCost&& arc_cost, VertexIndex v) const {
  VertexIndex best = kNoVertex;
  double best_cost = kUnreachable;
  std::uint32_t best_arcs = kNoArcs;
  for (ArcIndex a : graph.out_arcs(v)) { // increasing target index: the first of equals wins
    const VertexIndex w = graph.arc(a).target;
    if (cost_[w] == kUnreachable) {
      continue;
    }
    const double candidate = arc_cost(a) + cost_[w];
    const std::uint32_t candidate_arcs = arcs_[w] + 1;
    if (candidate == kUnreachable) {
      continue;
    }
    if (better(candidate, candidate_arcs, best_cost, best_arcs)) {
      best = w;
      best_cost = candidate;
      best_arcs = candidate_arcs;
    }
  }
  return best;
}

void TargetSearch::run_vertex_costs(const Graph& graph, std::span<const double> entry_cost,
                                    std::span<const VertexIndex> targets) {
  run(graph, [&](ArcIndex a) { return entry_cost[graph.arc(a).target]; }, targets);
}

void TargetSearch::run_arc_costs(const Graph& graph, std::span<const double> arc_cost,
                                 std::span<const VertexIndex> targets) {
  run(graph, [&](ArcIndex a) { return arc_cost[a]; }, targets);
}

VertexIndex TargetSearch::best_successor_vertex_costs(const Graph& graph, std::span<const double> entry_cost,
                                                      VertexIndex v) const {
  return best_successor(graph, [&](ArcIndex a) { return entry_cost[graph.arc(a).target]; }, v);
}

VertexIndex TargetSearch::best_successor_arc_costs(const Graph& graph, std::span<const double> arc_cost,
                                                   VertexIndex v) const {
  return best_successor(graph, [&](ArcIndex a) { return arc_cost[a]; }, v);
}

} // namespace hazsim
