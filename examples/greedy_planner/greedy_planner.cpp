// A greedy planner plugged into hazsim from outside its source tree (see
// docs/writing-a-planner.md). At each vertex it looks only one arc ahead: among the neighbours
// that bring the team closer to an exit (in arcs), it enters the one it believes safest; with
// `slack` = n it also accepts neighbours up to n arcs worse than the best one. Ties are broken at
// random, from the planner's own stream, so that the choice does not depend on vertex numbering.

#include <hazsim/map/path_search.hpp>
#include <hazsim/planners/planner_registry.hpp>

#include <memory>
#include <vector>

namespace {

class GreedyPlanner final : public hazsim::Planner {
public:
  explicit GreedyPlanner(std::int64_t slack) : slack_(slack) {}

  // Arcs to the nearest exit, once per mission: they do not depend on what the team believes.
  void begin_mission(const hazsim::MissionStart& start) override {
    hops_.assign(start.graph.arc_count(), 1.0);
    distance_.run_arc_costs(start.graph, hops_, start.exits);
  }

  hazsim::VertexIndex next_vertex(const hazsim::PlanningQuery& query) override {
    const hazsim::Graph& graph = query.graph;
    double closest = hazsim::kUnreachable;
    for (hazsim::ArcIndex a : graph.out_arcs(query.current)) {
      closest = std::min(closest, distance_.cost(graph.arc(a).target));
    }
    if (closest == hazsim::kUnreachable) {
      return hazsim::kNoVertex; // no neighbour leads to an exit: the mission ends as "stranded"
    }
    candidates_.clear();
    double safest = -1;
    for (hazsim::ArcIndex a : graph.out_arcs(query.current)) {
      const hazsim::VertexIndex w = graph.arc(a).target;
      if (distance_.cost(w) > closest + static_cast<double>(slack_)) {
        continue;
      }
      const double survival = query.survival[w]; // ŝ_w: the team's belief, never the truth
      if (survival > safest) {
        safest = survival;
        candidates_.assign(1, w);
      } else if (survival == safest) {
        candidates_.push_back(w);
      }
    }
    return candidates_[query.random.below(candidates_.size())];
  }

private:
  std::int64_t slack_;
  std::vector<double> hops_;
  hazsim::TargetSearch distance_;
  std::vector<hazsim::VertexIndex> candidates_;
};

} // namespace

// The entry point `hazsim --plugin` looks for. Registration names the planner for scenarios and
// declares its parameter, which hazsim checks (type, range) before it makes a planner.
extern "C" void hazsim_register_planners(hazsim::PlannerRegistry& registry) {
  registry.add("greedy", "one arc ahead: the safest neighbour that gets closer to an exit",
               {hazsim::ParameterSpec::integer("slack", 0, "also admit neighbours up to this many arcs worse")
                    .at_least(0)
                    .at_most(1000)},
               [](const hazsim::PlannerParameters& parameters) -> std::unique_ptr<hazsim::Planner> {
                 return std::make_unique<GreedyPlanner>(parameters.integer("slack"));
               });
}
