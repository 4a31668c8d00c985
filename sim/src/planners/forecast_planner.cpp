#include "hazsim/planners/forecast_planner.hpp"

#include "hazsim/planners/planner_registry.hpp"

#include <algorithm>
#include <limits>

namespace hazsim {

const ParameterSet<ForecastPlanner::Settings>& ForecastPlanner::parameters() {
  static const ParameterSet<Settings> declared =
      ParameterSet<Settings>()
          .number(kEpsilonParameter, &Settings::epsilon)
          .integer("samples", &Settings::samples, ParameterRange::closed(1, 100000),
                   "ignition-spread: fires drawn from the known model per mission, to forecast from");
  return declared;
}

ForecastPlanner::ForecastPlanner(const Settings& settings)
    : epsilon_(settings.epsilon), samples_(static_cast<std::uint32_t>(settings.samples)), risk_aware_(RiskAwarePlanner::Settings{settings.epsilon, SearchMode::incremental}) {
  parameters().require(settings, "forecast");
}

void ForecastPlanner::begin_mission(const MissionStart& start) {
  risk_aware_.begin_mission(start);
  sampled_ = false;
  if (start.hazard && (!forecast_ || !forecast_->made_for(*start.hazard, start.graph))) {
    forecast_.emplace(*start.hazard, start.graph);
  }
}

double ForecastPlanner::predicted_survival(const PlanningQuery& query, VertexIndex v, double arrival) const {
  if (query.trajectory) {
    return query.trajectory->survival(v, arrival);
  }
  return forecast_->survival(query, v, arrival);
}

bool ForecastPlanner::shut(const PlanningQuery& query, ArcIndex a, double departure) const {
  if (known_shut(query, a)) {
    return true;
  }
  if (!query.trajectory) {
    return false;
  }
  const double arrival = departure + query.graph.arc_time(a, query.speed);
  return query.trajectory->arc_closes_at(a) <= departure ||
         query.trajectory->vertex_closes_at(query.graph.arc(a).target) <= arrival;
}

VertexIndex ForecastPlanner::next_vertex(const PlanningQuery& query) {
  const bool knows_future = query.trajectory || (query.hazard && forecast_ && !query.hazard->spec.is_static());
  forecasting_ = knows_future && query.speed > 0;
  if (!forecasting_) {
    return risk_aware_.next_vertex(query);
  }
  if (!query.trajectory && !sampled_) { // the mission's fires, from the planner's own stream
    forecast_->sample_fires(query.random.next_u64(), samples_);
    sampled_ = true;
  }
  return search_in_time(query);
}

VertexIndex ForecastPlanner::search_in_time(const PlanningQuery& query) {
  const Graph& graph = query.graph;
  const std::size_t n = graph.vertex_count();
  constexpr double kNone = std::numeric_limits<double>::infinity();
  labels_.assign(n, Label{kNone, 0, 0, kNoVertex});
  settled_.assign(n, 0);
  heap_.clear();
  // A min-heap on (cost, arcs, vertex): the same tie rule as path_search.hpp's.
  const auto later = [](const Entry& a, const Entry& b) {
    return a.cost != b.cost ? a.cost > b.cost : a.arcs != b.arcs ? a.arcs > b.arcs : a.vertex > b.vertex;
  };
  labels_[query.current] = Label{0, 0, query.time, kNoVertex};
  heap_.push_back(Entry{0, 0, query.current});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const Entry top = heap_.back();
    heap_.pop_back();
    const VertexIndex u = top.vertex;
    if (settled_[u]) {
      continue;
    }
    settled_[u] = 1;
    if (u != query.current && graph.is_exit(u)) {
      return labels_[u].first; // the cheapest way out, as the forecasts see it
    }
    const Label from = labels_[u];
    for (const ArcIndex a : graph.out_arcs(u)) {
      const VertexIndex w = graph.arc(a).target;
      if (settled_[w] || shut(query, a, from.time)) {
        continue;
      }
      const double arrival = from.time + graph.arc_time(a, query.speed);
      const double cost = from.cost + survival_weight(predicted_survival(query, w, arrival), epsilon_);
      const Label candidate{cost, from.arcs + 1, arrival, u == query.current ? w : from.first};
      Label& label = labels_[w];
      if (cost < label.cost || (cost == label.cost && candidate.arcs < label.arcs)) {
        label = candidate;
        heap_.push_back(Entry{cost, candidate.arcs, w});
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
  return kNoVertex; // no exit can be reached
}

std::optional<DecisionExplanation> ForecastPlanner::explain(const PlanningQuery& query) const {
  if (forecasting_) {
    return std::nullopt;
  }
  return risk_aware_.explain(query);
}

void register_forecast_planner(PlannerRegistry& registry) {
  registry.add("forecast",
               "risk-aware on survivals forecast at the time of arrival, from the known hazard model (or the "
               "oracle's future); risk-aware where there is nothing to forecast",
               ForecastPlanner::parameters().specs(), [](const PlannerParameters& parameters) {
                 return std::make_unique<ForecastPlanner>(ForecastPlanner::parameters().settings(parameters));
               });
}

} // namespace hazsim
