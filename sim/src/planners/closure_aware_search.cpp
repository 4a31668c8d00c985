#include "hazsim/planners/closure_aware_search.hpp"

#include <algorithm>

namespace hazsim {

bool knows_closures(const PlanningQuery& query) {
  const auto any = [](std::span<const std::uint8_t> flags) {
    return std::find(flags.begin(), flags.end(), 1) != flags.end();
  };
  return any(query.closed) || any(query.closed_arcs);
}

bool known_shut(const PlanningQuery& query, ArcIndex a) {
  return (!query.closed_arcs.empty() && query.closed_arcs[a]) ||
         (!query.closed.empty() && query.closed[query.graph.arc(a).target]);
}

void ClosureAwareSearch::run(const PlanningQuery& query, std::span<const double> entry_cost) {
  around_closures_ = knows_closures(query);
  if (!around_closures_) {
    search_.run_vertex_costs(query.graph, entry_cost, query.exits);
    return;
  }
  const Graph& graph = query.graph;
  arc_cost_.resize(graph.arc_count());
  for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
    arc_cost_[a] = known_shut(query, a) ? kUnreachable : entry_cost[graph.arc(a).target];
  }
  search_.run_arc_costs(graph, arc_cost_, query.exits);
}

VertexIndex ClosureAwareSearch::best_successor(const Graph& graph, std::span<const double> entry_cost,
                                               VertexIndex v) const {
  return around_closures_ ? search_.best_successor_arc_costs(graph, arc_cost_, v)
                          : search_.best_successor_vertex_costs(graph, entry_cost, v);
}

double ClosureAwareSearch::arc_cost(const Graph& graph, std::span<const double> entry_cost, ArcIndex a) const {
  return around_closures_ ? arc_cost_[a] : entry_cost[graph.arc(a).target];
}

} // namespace hazsim
