#include "hazsim/planners/shortest_path_planner.hpp"

#include "hazsim/planners/closure_aware_search.hpp"
#include "hazsim/planners/planner_registry.hpp"

#include <algorithm>

namespace hazsim {

void ShortestPathPlanner::begin_mission(const MissionStart& start) {
  // A link with a time counts as the distance walked in that time (Graph::planning_length), so the
  // speed matters on maps that have one; a speed not said is taken as 1 m/s.
  const double speed = start.speed > 0 ? start.speed : 1.0;
  const bool same = searched_graph_ == &start.graph && arc_cost_.size() == start.graph.arc_count() &&
                    (searched_speed_ == speed || !start.graph.has_link_times()) &&
                    std::equal(start.exits.begin(), start.exits.end(), searched_exits_.begin(), searched_exits_.end());
  if (same) {
    return;
  }
  arc_cost_.resize(start.graph.arc_count());
  for (ArcIndex a = 0; a < start.graph.arc_count(); ++a) {
    arc_cost_[a] = metric_ == PathMetric::hops ? 1.0 : start.graph.planning_length(a, speed);
  }
  searched_speed_ = speed;
  search_.run_arc_costs(start.graph, arc_cost_, start.exits);
  searched_graph_ = &start.graph;
  searched_exits_.assign(start.exits.begin(), start.exits.end());
}

VertexIndex ShortestPathPlanner::next_vertex(const PlanningQuery& query) {
  around_closures_ = knows_closures(query);
  if (around_closures_) { // the shortest way that is still open, as far as the team knows
    open_arc_cost_.resize(arc_cost_.size());
    for (ArcIndex a = 0; a < arc_cost_.size(); ++a) {
      open_arc_cost_[a] = known_shut(query, a) ? kUnreachable : arc_cost_[a];
    }
    around_.run_arc_costs(query.graph, open_arc_cost_, query.exits);
    return around_.best_successor_arc_costs(query.graph, open_arc_cost_, query.current);
  }
  return search_.best_successor_arc_costs(query.graph, arc_cost_, query.current);
}

std::optional<DecisionExplanation> ShortestPathPlanner::explain(const PlanningQuery& query) const {
  std::vector<DecisionCandidate> candidates;
  for (ArcIndex a : query.graph.out_arcs(query.current)) {
    const VertexIndex w = query.graph.arc(a).target;
    const TargetSearch& search = around_closures_ ? around_ : search_;
    const std::vector<double>& cost = around_closures_ ? open_arc_cost_ : arc_cost_;
    if (search.cost(w) != kUnreachable && cost[a] != kUnreachable) {
      candidates.push_back({w, cost[a], search.cost(w), search.arcs(w) + 1, search.target(w), std::nullopt});
    }
  }
  return explain_cheapest(std::move(candidates));
}

const ParameterSet<ShortestPathPlanner::Settings>& ShortestPathPlanner::parameters() {
  static const ParameterSet<Settings> declared = ParameterSet<Settings>().choice(
      "metric", &Settings::metric, kPathMetricWords, "what a path's length counts: arcs (hops) or metres (length)");
  return declared;
}

void register_shortest_path_planner(PlannerRegistry& registry) {
  registry.add("shortest-path", "the paper's baseline: shortest path to the nearest exit, ignoring danger",
               ShortestPathPlanner::parameters().specs(),
               [](const PlannerParameters& parameters) {
                 return std::make_unique<ShortestPathPlanner>(ShortestPathPlanner::parameters().settings(parameters).metric);
               },
               [](const Graph& graph, const PlannerParameters& parameters) {
                 if (ShortestPathPlanner::parameters().settings(parameters).metric == PathMetric::length &&
                     graph.lengths_are_arcs()) {
                   throw PlannerParameterError("metric", "\"length\" needs link lengths, but the map has none (no "
                                                         "link gives a length and no linked vertices have "
                                                         "coordinates): every arc counts 1, so use \"hops\"");
                 }
               });
}

} // namespace hazsim
