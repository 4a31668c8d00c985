#include "hazsim/planners/spatial_planner.hpp"

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/planners/planner_registry.hpp"

#include <fmt/format.h>

namespace hazsim {

SpatialPlanner::SpatialPlanner(SpatialBeliefSettings settings, double epsilon)
    : spatial_(settings), search_(epsilon, SearchMode::incremental) {}

void SpatialPlanner::begin_mission(const MissionStart& start) {
  search_.begin_mission(start);
  first_query_ = true;
}

PlanningQuery SpatialPlanner::stored_query(const PlanningQuery& query) const {
  // The query with the spread beliefs: every other field is the caller's.
  PlanningQuery stored = query;
  stored.beliefs = spread_;
  stored.survival = survival_;
  stored.belief_revision = revision_;
  stored.changed = changed_;
  stored.all_changed = first_query_ || query.closures_changed;
  return stored;
}

PlanningQuery SpatialPlanner::spread_query(const PlanningQuery& query) {
  spread_ = spatial_.spread(query.graph, query.beliefs, query.observed, query.prior);
  const std::span<const DangerPmf> spread = spread_;
  const std::size_t n = spread.size();
  if (survival_.size() != n) {
    first_query_ = true;
  }
  changed_.clear();
  survival_.resize(n);
  for (VertexIndex v = 0; v < n; ++v) {
    // The team's own ŝ where it has observed; the spread marginal's elsewhere.
    const double s = query.observed[v] ? query.survival[v] : survival_probability(spread[v], query.tau);
    if (!first_query_ && s != survival_[v]) {
      changed_.push_back(v);
    }
    survival_[v] = s;
  }
  if (first_query_ || !changed_.empty()) {
    ++revision_;
  }
  return stored_query(query);
}

VertexIndex SpatialPlanner::next_vertex(const PlanningQuery& query) {
  if (query.observed.size() != query.beliefs.size()) {
    return search_.next_vertex(query); // the caller does not say what was observed: nothing to spread from
  }
  const PlanningQuery spread = spread_query(query);
  first_query_ = false;
  return search_.next_vertex(spread);
}

std::optional<DecisionExplanation> SpatialPlanner::explain(const PlanningQuery& query) const {
  if (query.observed.size() != query.beliefs.size()) {
    return search_.explain(query);
  }
  return search_.explain(stored_query(query));
}

const SharedParameter kCouplingParameter{
    "coupling", ParameterRange::closed_open(0, 1),
    fmt::format("λ: the chance that a neighbour shares a vertex's danger level (default: fitted on "
                "scenarios/families/training/, {})",
                kFittedCoupling)};

const ParameterSet<SpatialPlanner::Settings>& SpatialPlanner::parameters() {
  static const ParameterSet<Settings> declared =
      ParameterSet<Settings>()
          .number(kCouplingParameter, &Settings::coupling)
          .integer("iterations", &Settings::iterations, ParameterRange::closed(1, 10000),
                   "sweeps of loopy belief propagation at most per replan")
          .number(kEpsilonParameter, &Settings::epsilon);
  return declared;
}

void register_spatial_planner(PlannerRegistry& registry) {
  registry.add("spatial",
               "the risk-aware search on beliefs spread by a Markov random field over the map (an observed hazard "
               "raises the danger expected next to it)",
               SpatialPlanner::parameters().specs(), [](const PlannerParameters& parameters) {
                 const SpatialPlanner::Settings settings = SpatialPlanner::parameters().settings(parameters);
                 SpatialBeliefSettings spread;
                 spread.coupling = settings.coupling;
                 spread.iterations = settings.iterations;
                 return std::make_unique<SpatialPlanner>(spread, settings.epsilon);
               });
}

} // namespace hazsim
