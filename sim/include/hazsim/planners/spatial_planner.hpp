#pragma once
//! \file spatial_planner.hpp
//! The risk-aware planner on beliefs that spread (spatial_beliefs.hpp): before each replan the
//! beliefs of the vertices the team has not observed are replaced by their marginals under the
//! pairwise field given what it has observed, and the paper's search (risk_aware_planner.hpp) runs
//! on the survival ŝ_j = Σ_{d≤τ} m_j(d) they give. A vertex seen burning makes its unseen neighbours
//! look worse, so the team turns away before walking into the rest of the blob. With coupling 0
//! it is the risk-aware planner. The prior belief behind it: a Markov random field over the map's
//! adjacency (a Potts-like model: Besag 1974, "Spatial interaction and the statistical analysis of
//! lattice systems"), inferred by loopy belief propagation.
//!
//! The default coupling is fitted (study/spatial_coupling_fit.hpp) on the families in
//! scenarios/families/training/, drawn with their own seeds — never on the scenarios it is scored
//! on; tests/study/spatial_coupling_fit_test.cpp re-fits it. Cost per replan: the propagation
//! (O(iterations · |E|)) plus the incremental search on the vertices whose ŝ moved.

#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/planner_parameters.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/planners/spatial_beliefs.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class PlannerRegistry;

//! The parameter `coupling` (λ of spatial_beliefs.hpp) of `spatial` and `hindsight`.
extern const SharedParameter kCouplingParameter;

class SpatialPlanner final : public Planner {
public:
  struct Settings {
    double coupling = kFittedCoupling;
    std::uint32_t iterations = SpatialBeliefSettings{}.iterations;
    double epsilon = RiskAwarePlanner::kDefaultEpsilon;
  };
  //! Its parameters, declared once (planner_parameters.hpp).
  static const ParameterSet<Settings>& parameters();

  SpatialPlanner(SpatialBeliefSettings settings, double epsilon);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override;

private:
  // The query with the spread beliefs in place of the team's; `changed` lists the vertices whose
  // spread ŝ moved since the mission's previous query.
  PlanningQuery spread_query(const PlanningQuery& query);
  PlanningQuery stored_query(const PlanningQuery& query) const;

  SpatialBeliefs spatial_;
  RiskAwarePlanner search_;
  std::span<const DangerPmf> spread_; // the last spread (held by spatial_ until its next call)
  std::vector<double> survival_;
  std::vector<VertexIndex> changed_;
  std::uint64_t revision_ = 0;
  bool first_query_ = true;
};


//! Registers `spatial` (parameters: coupling, iterations, epsilon).
void register_spatial_planner(PlannerRegistry& registry);

} // namespace hazsim
