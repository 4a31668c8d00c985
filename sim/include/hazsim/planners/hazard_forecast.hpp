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
//! - ignition-spread (Ling & Williamson 1985): the known model is sampled forward — `samples` fires
//!   drawn from its distributions (its ignitions, listed or drawn from their segment, and its
//!   delays), with the planner's own random numbers, never the run's — giving each vertex's
//!   ignition time T in each sample. A belief b_v(d) about the level at t_obs keeps the samples it
//!   does not contradict (v not burning at t_obs, or burning no longer than the stages take to pass
//!   d), and the level at arrival is max(d, stage(arrival − T)) where T ≤ arrival, else d. Only v's
//!   own observation conditions its forecast (a marginal forecast, not a filter over all of them).
//!
//! A vertex never observed is taken as its belief (the prior) at time 0. The static model forecasts
//! nothing: the prediction is ŝ itself.

#include "hazsim/map/undirected_adjacency.hpp"
#include "hazsim/planners/planner.hpp"

#include <cstdint>
#include <vector>

namespace hazsim {

class HazardForecast {
public:
  //! Prepares the per-vertex rates of `hazard` on `graph`.
  HazardForecast(const KnownHazard& hazard, const Graph& graph);

  //! ignition-spread: draws `samples` fires from the model with the stream keyed by `seed` (a
  //! planner draws it from its own stream, once per mission); nothing for the other models.
  void sample_fires(std::uint64_t seed, std::uint32_t samples);

  //! The predicted survival under the query's τ of entering v at `arrival` (seconds).
  double survival(const PlanningQuery& query, VertexIndex v, double arrival) const;

  //! Whether this forecast was made for `hazard` on `graph` (a planner keeps one across missions).
  bool made_for(const KnownHazard& hazard, const Graph& graph) const;

private:
  double linear_spread_survival(const PlanningQuery& query, VertexIndex v, double observed, double arrival) const;
  double ignition_survival(const PlanningQuery& query, VertexIndex v, double observed, double arrival) const;

  const HazardSpec* spec_;
  const Graph* graph_;
  std::span<const std::uint32_t> segment_of_vertex_;
  UndirectedAdjacency adjacency_;
  std::vector<double> step_mean_; // linear-spread: m_v
  std::vector<double> step_sd_;   // linear-spread: σ_v
  std::vector<VertexIndex> ignition_pool_; // ignition-spread: the ignition segment's vertices
  std::uint32_t samples_ = 0;
  std::vector<double> ignition_time_;      // [sample][vertex]
};

} // namespace hazsim
