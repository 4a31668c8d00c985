#pragma once
//! \file forecast_planner.hpp
//! `forecast`: the risk-aware planner on survivals predicted at the time the team would arrive
//! (docs/semantics.md §3.9). Where the team knows the hazard model (`known = true`), each vertex's
//! ŝ is forecast from its belief, the age of its last observation and the model (hazard_forecast.hpp);
//! under the oracle modality the run's own future is used instead (the headroom of forecasting).
//! The search is a time-dependent Dijkstra forward from the current vertex: labels are settled in
//! order of cost (−log of the predicted survival, summed), each vertex keeping the time its
//! cheapest path arrives, so a path's survivals are predicted in the order it meets them. (This is
//! label-setting on cost alone: a costlier path that arrives earlier is not kept, so the answer is
//! the optimum only when forecasts do not improve with delay.) With nothing to forecast — a static
//! hazard, or a model the team is not told — it is the risk-aware planner, decision for decision.

#include "hazsim/planners/closure_aware_search.hpp"
#include "hazsim/planners/hazard_forecast.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_parameters.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace hazsim {

class PlannerRegistry;

class ForecastPlanner final : public Planner {
public:
  struct Settings {
    double epsilon = RiskAwarePlanner::kDefaultEpsilon;
    std::int64_t samples = 64; //!< ignition-spread: fires drawn from the model per mission
  };
  static const ParameterSet<Settings>& parameters();
  explicit ForecastPlanner(const Settings& settings);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! The risk-aware planner's explanation when it decided; nothing for the time-dependent search.
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override;

private:
  //! ŝ of entering v at `arrival`: the oracle's, the model's forecast, or ŝ itself.
  double predicted_survival(const PlanningQuery& query, VertexIndex v, double arrival) const;
  //! Whether the team must not plan through arc a when it would set out on it at `departure`.
  bool shut(const PlanningQuery& query, ArcIndex a, double departure) const;
  VertexIndex search_in_time(const PlanningQuery& query);

  double epsilon_;
  std::uint32_t samples_;
  RiskAwarePlanner risk_aware_; // when there is nothing to forecast
  bool sampled_ = false;        // this mission's fires are drawn
  bool forecasting_ = false;    // the last answer came from the time-dependent search
  std::optional<HazardForecast> forecast_;
  struct Label {
    double cost;
    std::uint32_t arcs;
    double time;
    VertexIndex first; // the first step of the path from the current vertex
  };
  std::vector<Label> labels_;
  std::vector<std::uint8_t> settled_;
  struct Entry {
    double cost;
    std::uint32_t arcs;
    VertexIndex vertex;
  };
  std::vector<Entry> heap_;
};

void register_forecast_planner(PlannerRegistry& registry);

} // namespace hazsim
