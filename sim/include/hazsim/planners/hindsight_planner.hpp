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
//! With `beliefs = "spatial"` the level of an unobserved vertex is drawn from its marginal under
//! the spreading field of spatial_beliefs.hpp given what the team has observed (then an image of
//! that level), not from the prior: the worlds put more hazards next to observed ones. The vertices
//! are drawn independently from their marginals (the field's correlations between two unobserved
//! vertices are not sampled).
//!
//! The sampled worlds come from the query's ObservationSimulator, which knows the pools but not the
//! images a run drew; without one (a replay) every vertex keeps ŝ_j and the planner is the
//! risk-aware one. Cost per replan: `samples` full searches (O(samples · |E| log |V|)).
//!
//! Per-run metrics (planner_metrics.hpp): `decisions`, the replans at which two or more
//! neighbours reach an exit (a real choice), and `contested`, those of them that the sampled
//! worlds did not agree on: in at least one world another neighbour's way out survives strictly
//! better than the chosen one's, so the choice is the worlds' vote, not what every world says.
//! Without a simulator (one world) no decision is contested. A margin on the mean survivals
//! (within 0.01, or 1 %) was tried first and counted nearly everything: at τ = 1 every mean is
//! below 0.01, and at high τ the neighbour that steps back and takes the chosen way out is within
//! 1 % of it. Both are counts over the mission, fixed by the queries and the planner's random
//! streams, so the same on any thread count; the cost is O(samples · degree) per replan.

#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/closure_aware_search.hpp"
#include "hazsim/planners/closure_aware_search.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/planners/spatial_beliefs.hpp"
#include "hazsim/planners/unknown_images.hpp"

#include "hazsim/planners/planner_parameters.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace hazsim {

class PlannerRegistry;

//! Where hindsight's sampled worlds take an unobserved vertex's level.
enum class HindsightBeliefs { independent, spatial };
inline const EnumText<HindsightBeliefs> kHindsightBeliefsWords{{HindsightBeliefs::independent, "independent"},
                                                               {HindsightBeliefs::spatial, "spatial"}};

class HindsightPlanner final : public Planner {
public:
  static constexpr std::int64_t kDefaultSamples = 16;
  struct Settings {
    std::int64_t samples = kDefaultSamples;
    UnknownImages unknown = UnknownImages::prior;
    HindsightBeliefs beliefs = HindsightBeliefs::independent;
    double coupling = kFittedCoupling;
    double epsilon = 1e-6;
  };
  //! Its parameters, declared once (planner_parameters.hpp).
  static const ParameterSet<Settings>& parameters();

  //! `spread`: draw unobserved levels from the field's marginals (unknown must be prior).
  HindsightPlanner(std::int64_t samples, UnknownImages unknown, double epsilon,
                   std::optional<SpatialBeliefSettings> spread = std::nullopt);

  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  //! decisions, contested (in that order).
  void report_metrics(std::span<double> values) const override;

private:
  double weight(double survival) const;
  // Fills weights_ with one sampled world; `marginals` are the spread beliefs (empty: the prior).
  void sample_world(const PlanningQuery& query, std::span<const DangerPmf> marginals);
  void count_decision(std::size_t chosen, std::size_t worlds);

  std::int64_t samples_;
  UnknownImages unknown_;
  double epsilon_;
  std::vector<double> weights_;
  std::vector<double> mean_survival_; // per out-neighbour of the current vertex
  std::vector<double> mean_arcs_;
  ClosureAwareSearch search_; // around the closures the team knows of
  std::optional<SpatialBeliefs> spatial_;
  std::uint64_t decisions_ = 0; // this mission's, for report_metrics
  std::uint64_t contested_ = 0;
  std::vector<double> world_survival_; // [world · neighbours + i]: each neighbour's way out per world (−1: none)
};

//! Registers `hindsight` (parameters: samples, unknown = "pools" | "prior", beliefs =
//! "independent" | "spatial", coupling, epsilon).
void register_hindsight_planner(PlannerRegistry& registry);

} // namespace hazsim
