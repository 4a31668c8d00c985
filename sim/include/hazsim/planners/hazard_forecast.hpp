#pragma once
//! \file hazard_forecast.hpp
//! The survival of entering a vertex at a later time, predicted from what the team believes about
//! it now, when it last observed it, and the hazard model it knows (KnownHazard): the forecast
//! planner's model (docs/semantics.md §3.9). It propagates the model's parameter distributions
//! forward from each vertex's belief, one vertex at a time:
//!
//! - linear-spread (basfora/milp_sim's model): over k hazard steps z_v grows by
//!   Δz = ξ_v·k + Σ_u λ_vu·(z_u(t−1) − z_u(t_obs−1)). With the neighbours growing at their mean rate,
//!   Δz ≈ N(k·m_v, (k·σ_v)²), m_v = E ξ_v + Σ_u E λ_vu · E ξ_u and σ_v the sd of ξ_v (ξ is drawn
//!   once per run, so its sd scales with k). A belief b_v(d) is read as z uniform over the level's
//!   rounding interval [d − ½, d + ½), so P(level ≤ τ at arrival) = Σ_d b_v(d)·P(d + U + Δz < τ + ½)
//!   with U ~ U(−½, ½): a closed form in Φ (∫Φ = xΦ + φ).
//! - ignition-spread (Ling & Williamson 1985): a level at or above the first stage's means burning.
//!   A burning vertex seen at level d has burnt at least as long as the stages take to reach d, and
//!   follows the stages on from there; one that is not burning ignites by the arrival with
//!   probability 1 − Π_u (1 − P(u burning)·F_uv(arrival − t_obs(u))), F the link's delay CDF
//!   (one hop: fire further away is not counted), and is then at the first stage's level.
//!
//! A vertex never observed is taken as its belief (the prior) at time 0. The static model forecasts
//! nothing: the prediction is ŝ itself.

#include "hazsim/map/undirected_adjacency.hpp"
#include "hazsim/planners/planner.hpp"

#include <vector>

namespace hazsim {

class HazardForecast {
public:
  //! Prepares the per-vertex rates of `hazard` on `graph`.
  HazardForecast(const KnownHazard& hazard, const Graph& graph);

  //! The predicted survival under the query's τ of entering v at `arrival` (seconds).
  double survival(const PlanningQuery& query, VertexIndex v, double arrival) const;

  //! Whether this forecast was made for `hazard` on `graph` (a planner keeps one across missions).
  bool made_for(const KnownHazard& hazard, const Graph& graph) const;

private:
  double linear_spread_survival(const PlanningQuery& query, VertexIndex v, double observed, double arrival) const;
  double ignition_survival(const PlanningQuery& query, VertexIndex v, double observed, double arrival) const;
  //! P(the delay from a neighbour ≤ `elapsed`) along neighbour slot `slot` of the adjacency.
  double delay_cdf(std::uint32_t slot, double elapsed) const;

  const HazardSpec* spec_;
  const Graph* graph_;
  UndirectedAdjacency adjacency_;
  std::vector<double> step_mean_; // linear-spread: m_v
  std::vector<double> step_sd_;   // linear-spread: σ_v
  std::vector<SpreadDelayParameters> slot_delay_; // ignition-spread: per neighbour slot
  std::vector<double> slot_length_;
};

} // namespace hazsim
