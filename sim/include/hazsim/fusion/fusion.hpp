#pragma once
//! \file fusion.hpp
//! Bayesian fusion of danger estimates (paper Eq. 10–11): assuming the estimates are
//! conditionally independent given the true danger d,
//!   p(D = d | y_V, y_L¹ … y_Lᵐ) ∝ l_V(y_V | d) · Πₖ l_L(y_Lᵏ | d) · p(d),
//! accumulated in log space so that any number of words can be fused without underflow. The one
//! implementation used by the fusion table and by the simulator's beliefs.
//!
//! An estimate may also be fused with an exponent w, multiplying in l(y | d)^w (adding w · log l):
//! the *tempered* or *power* likelihood. When several estimates are not independent given d —
//! words that annotators of one image chose together — their product counts shared evidence more
//! than once, and a common exponent α < 1 on the words discounts it (fusion/tempering.hpp fits α).
//! w = 1 adds exactly log l, so the untempered posterior is unchanged bit for bit.

#include "hazsim/core/danger.hpp"
#include "hazsim/perception/likelihood_matrix.hpp"

namespace hazsim {

struct FusionSettings {
  //! p(d); uniform by default, as in the paper.
  DangerPmf prior{0.2, 0.2, 0.2, 0.2, 0.2};
  //! Likelihood entries below this are raised to it. A likelihood estimated from a few hundred
  //! samples has zeros that are sampling artefacts; unfloored, one such zero would rule a level
  //! out for good whatever the other estimates say.
  double likelihood_floor = 1e-3;
};

//! A posterior over danger levels, updated one estimate at a time.
class DangerPosterior {
public:
  //! Starts at the prior; throws std::invalid_argument for a prior that is not a PMF with
  //! positive entries or a floor outside (0, 1).
  explicit DangerPosterior(const FusionSettings& settings = {});

  //! Multiplies in l̄(estimate | d)^exponent for every d, where l̄ = max(l, floor): the floor
  //! applies before the exponent. Throws std::invalid_argument for an estimate outside 1..5 or an
  //! exponent that is negative or not finite (0 ignores the estimate).
  void observe(const LikelihoodMatrix& likelihood, int estimate, double exponent = 1.0);

  //! The same with the row's logs already taken: `log_row[d − 1]` = log max(l(estimate | d), floor)
  //! (FloorLogLikelihood holds them), so that fusing many estimates takes no logarithm; the sums
  //! are the same as observe()'s, bit for bit.
  void observe_logs(const std::array<double, kDangerLevels>& log_row, double exponent = 1.0);

  //! The normalised posterior.
  DangerPmf pmf() const;
  //! The maximum a posteriori level; ties go to the lower level.
  int map_estimate() const;
  //! Number of estimates fused so far.
  int observations() const { return observations_; }

private:
  std::array<double, kDangerLevels> log_weight_{};
  double floor_;
  int observations_ = 0;
};

//! The floored log-likelihoods log max(l(i | d), floor) of a matrix, taken once: what a posterior
//! adds per estimate (DangerPosterior::observe_logs).
class FloorLogLikelihood {
public:
  FloorLogLikelihood() = default;
  FloorLogLikelihood(const LikelihoodMatrix& likelihood, double floor);
  //! The row of estimate i (1..5).
  const std::array<double, kDangerLevels>& row(int estimate) const {
    return rows_[static_cast<std::size_t>(estimate - 1)];
  }

private:
  std::array<std::array<double, kDangerLevels>, kDangerLevels> rows_{};
};

//! Σ_{d ≤ τ} pmf(d), at most 1: the estimated chance of surviving a location at tolerance τ.
double survival_probability(const DangerPmf& pmf, int tau);

//! The level with the highest probability; ties go to the lower level.
int most_probable_level(const DangerPmf& pmf);

} // namespace hazsim
