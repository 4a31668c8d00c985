#pragma once
//! \file vision_surrogate_fit.hpp
//! Fitting the surrogate CNN (vision_surrogate.hpp) to a row of the paper's Table I on a set of
//! images: their votes and ground truths D̃ and the row's three numbers, nothing else. Which images
//! is the caller's choice (vision_perception.hpp's SurrogateCalibration): by default the 101 test
//! images Table I was measured on, or the train+val images.
//!
//! 1. σ and ρ: the surrogate's *expected* metrics over its noise (exact, from
//!    surrogate_level_distribution) are matched to the row's test metrics by least squares on
//!      ((top-1 − target) / 5 %)² + ((RMSE − target) / 0.10)² + ((off-by-1 − target) / 5 %)²,
//!    each misfit measured in about one standard error of that metric on the paper's 101 test
//!    images. The expected RMSE is the square root of the expected squared error. A grid over
//!    (log σ, ρ) finds the basin; Eigen's Levenberg–Marquardt (MINPACK) polishes the minimum in
//!    (log σ, u) with ρ = sin² u, which keeps ρ in [0, 1].
//! 2. T (which does not move y_V): Boost's Brent minimiser finds the T that minimises the mean
//!    KL(p ‖ c) from each image's vote PMF p to its realised confidence c — the loss the paper's
//!    networks were trained on — with the noise of the given seed.

#include "hazsim/core/danger.hpp"
#include "hazsim/perception/metrics.hpp"
#include "hazsim/vision/vision_surrogate.hpp"

#include <cstdint>
#include <span>

namespace hazsim {

//! The images a surrogate is fitted on.
struct SurrogateFitImages {
  std::span<const DangerVotes> votes;
  std::span<const int> truth;           //!< D̃ of each image
  std::span<const std::uint64_t> image; //!< each image's index in the dataset (its noise stream)
};

//! The three metrics a fit aims at (fractions for top-1 and off-by-1, as DangerMetrics).
struct MetricTarget {
  double top1 = 0;
  double rmse = 0;
  double off_by_one = 0;
};

//! The result of a fit.
struct SurrogateFit {
  SurrogateParameters parameters;
  DangerMetrics expected; //!< expected metrics on the fitted images at the fitted parameters
  double misfit = 0;      //!< the least-squares objective at the fit (dimensionless)
  double mean_kl = 0;     //!< mean KL(p ‖ c) at the fitted T
};

//! Expected top-1, RMSE (√ of the expected squared error) and off-by-1 of the surrogate's y_V.
DangerMetrics expected_surrogate_metrics(std::span<const DangerVotes> votes, std::span<const int> truth,
                                         const SurrogateParameters& parameters);

//! The least-squares objective of expected metrics against a target.
double metric_misfit(const DangerMetrics& expected, const MetricTarget& target);

//! Fits σ and ρ to `target`, then T, with α = `smoothing`; throws std::invalid_argument for an
//! empty image set or spans of different lengths.
SurrogateFit fit_surrogate(const SurrogateFitImages& images, const MetricTarget& target, std::uint64_t seed,
                           double smoothing = SurrogateParameters{}.smoothing);

//! Mean KL(p ‖ c) over the images, for the realised confidences under `seed`.
double mean_confidence_kl(const SurrogateFitImages& images, const SurrogateParameters& parameters, std::uint64_t seed);

} // namespace hazsim
