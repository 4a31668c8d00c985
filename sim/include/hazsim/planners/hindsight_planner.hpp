#pragma once
//! \file hindsight_planner.hpp
//! Hindsight optimisation by determinisation (Chong, Givan & Chang 2000, "A framework for
//! simulation-based network control via hindsight optimization"; Yoon, Fern, Givan & Kambhampati
//! 2008, "Probabilistic planning via determinization in hindsight"). At each replan it samples
//! `samples` worlds from what the team knows: a vertex the team has not observed shows an image
//! drawn from the prior (`unknown = "prior"`, the default: a level from p(d), then an image of that
//! level) or from its segment's pool (`"pools"`, as a run draws one), and entering it survives with
//! that image's Σ_{d≤τ} p_j(d); an observed vertex keeps the team's ŝ_j. `"pools"` gives the planner
//! the scenario's segments — which parts of the building hold which scenes — that the risk-aware
//! planner, believing the prior everywhere unobserved, does not have: compare planners on the same
//! information (docs/semantics.md, the planners). In each world it finds the
//! safest way to an exit (the risk-aware search on −log max(s, ε)), and it takes the first arc
//! whose mean survival over the worlds is highest; ties: fewer arcs on average, then the lower
//! index (the reason for the arcs: see docs/semantics.md, the tie rules).
//!
//! The sampled worlds come from the query's ObservationSimulator, which knows the pools but not the
//! images a run drew; without one (a replay) every vertex keeps ŝ_j and the planner is the
//! risk-aware one. Cost per replan: `samples` full searches (O(samples · |E| log |V|)).

#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/unknown_images.hpp"

#include <cstdint>
#include <vector>

namespace hazsim {

class PlannerRegistry;

class HindsightPlanner final : public Planner {
public:
  static constexpr std::int64_t kDefaultSamples = 16;
  HindsightPlanner(std::int64_t samples, UnknownImages unknown, double epsilon);

  VertexIndex next_vertex(const PlanningQuery& query) override;

private:
  double weight(double survival) const;
  // Fills weights_ with one sampled world.
  void sample_world(const PlanningQuery& query);

  std::int64_t samples_;
  UnknownImages unknown_;
  double epsilon_;
  std::vector<double> weights_;
  std::vector<double> mean_survival_; // per out-neighbour of the current vertex
  std::vector<double> mean_arcs_;
  TargetSearch search_;
};

//! Registers `hindsight` (parameters: samples, unknown = "pools" | "prior", epsilon).
void register_hindsight_planner(PlannerRegistry& registry);

} // namespace hazsim
