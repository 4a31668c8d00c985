#pragma once
//! \file shortest_path_planner.hpp
//! The paper's baseline: the shortest path to the nearest exit, ignoring danger. `metric` is
//! "hops" (arcs, the default: the school graph's arcs are corridor segments of similar length)
//! or "length" (arc lengths). Ties: see path_search.hpp.

#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_parameters.hpp"

#include <vector>

namespace hazsim {

class PlannerRegistry;

enum class PathMetric { hops, length };
inline const EnumText<PathMetric> kPathMetricWords{{PathMetric::hops, "hops"}, {PathMetric::length, "length"}};

class ShortestPathPlanner final : public Planner {
public:
  struct Settings {
    PathMetric metric = PathMetric::hops;
  };
  //! Its parameters, declared once (planner_parameters.hpp).
  static const ParameterSet<Settings>& parameters();

  explicit ShortestPathPlanner(PathMetric metric = PathMetric::hops) : metric_(metric) {}

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! Every out-neighbour that reaches an exit, with its step cost and its best way out.
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override;

private:
  PathMetric metric_;
  std::vector<double> arc_cost_;
  TargetSearch search_;
  // Once the team knows of a closure: the search over the arcs still open, per replan.
  TargetSearch around_;
  std::vector<double> open_arc_cost_;
  bool around_closures_ = false;
  const Graph* searched_graph_ = nullptr; // the costs ignore beliefs: one search per map suffices
  std::vector<VertexIndex> searched_exits_;
  double searched_speed_ = 0;             // the speed its timed links were costed at
};

//! Registers `shortest-path` (parameter: metric = "hops" | "length").
void register_shortest_path_planner(PlannerRegistry& registry);

} // namespace hazsim
