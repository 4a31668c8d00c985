#pragma once
//! \file calibration.hpp
//! How well probability forecasts ŝ ∈ [0, 1] of a binary event match the outcomes o ∈ {0, 1}:
//!   Brier score   (1/N) Σ (ŝ − o)²: the mean squared error of the forecast (0 is perfect)
//!   ECE           the expected calibration error over B equal-width bins of ŝ,
//!                 Σ_b (n_b / N) |mean ŝ_b − mean o_b|, with bin b = [b/B, (b+1)/B) (the last bin
//!                 holds ŝ = 1)
//! and the per-bin means a reliability diagram plots (mean o_b against mean ŝ_b: a calibrated
//! forecast lies on the diagonal). Sums are added in the order the forecasts are given, so a
//! caller that adds them in a fixed order gets the same result on any number of threads.

#include <cstddef>
#include <vector>

namespace hazsim {

//! One bin of a reliability diagram.
struct CalibrationBin {
  double low = 0, high = 0;  //!< its range of ŝ
  std::size_t count = 0;     //!< n_b
  double mean_estimate = 0;  //!< mean ŝ in the bin (NaN when empty)
  double mean_outcome = 0;   //!< mean o in the bin (NaN when empty)
};

//! The summary of N forecasts.
struct CalibrationSummary {
  std::size_t count = 0;     //!< N
  double brier = 0;          //!< (1/N) Σ (ŝ − o)²
  double ece = 0;            //!< Σ_b (n_b/N) |mean ŝ_b − mean o_b|
  double mean_estimate = 0;  //!< mean ŝ
  double mean_outcome = 0;   //!< mean o: the observed frequency
  std::vector<CalibrationBin> bins;
};

//! Adds forecasts one at a time (or whole accumulators, in a fixed order).
class CalibrationAccumulator {
public:
  //! `bins` equal-width bins on [0, 1]; throws std::invalid_argument for bins < 1.
  explicit CalibrationAccumulator(int bins = 10);

  //! One forecast ŝ and its outcome; throws std::invalid_argument for ŝ outside [0, 1] or NaN.
  void add(double estimate, bool outcome);
  //! Adds another accumulator's forecasts (same bins; std::invalid_argument otherwise).
  void merge(const CalibrationAccumulator& other);

  //! The summary; all zero (and NaN bin means) for no forecast.
  CalibrationSummary summary() const;

private:
  std::size_t count_ = 0;
  double squared_error_ = 0, estimate_sum_ = 0, outcome_sum_ = 0;
  std::vector<std::size_t> bin_count_;
  std::vector<double> bin_estimate_, bin_outcome_;
};

} // namespace hazsim
