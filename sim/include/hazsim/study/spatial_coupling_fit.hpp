#pragma once
//! \file spatial_coupling_fit.hpp
//! Fits λ, the coupling of the spreading beliefs (planners/spatial_beliefs.hpp), on generated
//! families: for every scenario of every family, every pair of neighbouring vertices (u, v) of the
//! map (both orders) contributes the joint of their ground-truth levels, q_u(a) q_v(b) with q_v the
//! share of each level D̃ among the images of v's pool (a run draws each vertex's image from its
//! pool independently). λ maximises the expected log-likelihood of the model
//! P(d_u = a | d_v = b) = λ [a = b] + (1 − λ) P(a) under those counts, P being the prior of the
//! families' base scenarios (all must have the same). The log-likelihood is concave in λ; its
//! maximum is found by bisection on the derivative. Nothing is simulated: the fit reads the
//! generated segments and the dataset only.

#include "hazsim/core/danger.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/study/family.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hazsim {

struct SpatialCouplingFit {
  double coupling = 0;         //!< λ̂ ∈ [0, 1)
  double log_likelihood = 0;   //!< per ordered pair, at λ̂ (nats)
  double independent_log_likelihood = 0; //!< per ordered pair, at λ = 0
  double same_level = 0;       //!< the share of pairs whose levels agree (under the counts)
  DangerPmf prior{};           //!< P
  std::uint64_t scenarios = 0;
  double pairs = 0;            //!< ordered neighbour pairs counted (each scenario's map)
  std::vector<std::string> families;
};

//! The fit over `families` (their generators and bases as a study makes them). InputError for a
//! family whose scenes the dataset lacks, or bases whose priors differ.
SpatialCouplingFit fit_spatial_coupling(std::span<const FamilySpec> families, const Dataset& dataset,
                                        const PlannerRegistry& registry);

//! λ maximising Σ_{a,b} counts[a][b] log(λ [a = b] + (1 − λ) prior[a]) over [0, 1).
double fit_coupling_to_counts(const std::array<DangerPmf, kDangerLevels>& counts, const DangerPmf& prior);

} // namespace hazsim
