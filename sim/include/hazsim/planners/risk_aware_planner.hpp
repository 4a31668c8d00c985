#pragma once
//! \file risk_aware_planner.hpp
//! The paper's receding-horizon heuristic (Sec. VIII-A): weight entering vertex j by
//! −log ŝ_j, find the safest path from the current vertex to any exit (the path maximising
//! Π ŝ_j) by one multi-target search from the exits, and take its first arc; the mission then
//! observes and asks again.
//!
//! ŝ_j is clamped below at ε (parameter `epsilon`, default 1e-6) before the logarithm: a belief
//! that rules survival out (full knowledge of a vertex above τ, an oracle PMF with no mass ≤ τ)
//! would otherwise give an infinite weight, and every path through such vertices would tie at
//! infinity; with the clamp each such vertex costs −log ε ≈ 13.8, so the planner still prefers
//! crossing one deadly vertex to crossing two when nothing else is left. Ties: see path_search.hpp.

#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/planner.hpp"

#include <vector>

namespace hazsim {

class PlannerRegistry;

class RiskAwarePlanner final : public Planner {
public:
  static constexpr double kDefaultEpsilon = 1e-6;
  //! ε must lie in (0, 1).
  explicit RiskAwarePlanner(double epsilon = kDefaultEpsilon);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! Every out-neighbour that reaches an exit, with its step cost and its best way out.
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override;

  //! The weight of entering a vertex whose estimated survival is ŝ: −log clamp(ŝ, ε, 1), never negative.
  double weight(double survival) const;

private:
  double epsilon_;
  std::vector<double> entry_cost_;
  TargetSearch search_;
  std::uint64_t searched_revision_ = 0;
  bool searched_ = false;
};

//! Registers `risk-aware` (parameter: epsilon).
void register_risk_aware_planner(PlannerRegistry& registry);

} // namespace hazsim
