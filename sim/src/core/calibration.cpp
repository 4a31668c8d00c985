#include "hazsim/core/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hazsim {

CalibrationAccumulator::CalibrationAccumulator(int bins) {
  if (bins < 1) {
    throw std::invalid_argument("calibration: need at least one bin");
  }
  const auto size = static_cast<std::size_t>(bins);
  bin_count_.assign(size, 0);
  bin_estimate_.assign(size, 0.0);
  bin_outcome_.assign(size, 0.0);
}

void CalibrationAccumulator::add(double estimate, bool outcome) {
  if (!(estimate >= 0 && estimate <= 1)) {
    throw std::invalid_argument("calibration: a forecast outside [0, 1]");
  }
  const double o = outcome ? 1.0 : 0.0;
  const std::size_t bins = bin_count_.size();
  // floor(ŝ · B) for ŝ < 1; ŝ = 1 belongs to the last bin.
  const auto bin = std::min(bins - 1, static_cast<std::size_t>(estimate * static_cast<double>(bins)));
  ++count_;
  squared_error_ += (estimate - o) * (estimate - o);
  estimate_sum_ += estimate;
  outcome_sum_ += o;
  ++bin_count_[bin];
  bin_estimate_[bin] += estimate;
  bin_outcome_[bin] += o;
}

void CalibrationAccumulator::merge(const CalibrationAccumulator& other) {
  if (other.bin_count_.size() != bin_count_.size()) {
    throw std::invalid_argument("calibration: merging accumulators with different bins");
  }
  count_ += other.count_;
  squared_error_ += other.squared_error_;
  estimate_sum_ += other.estimate_sum_;
  outcome_sum_ += other.outcome_sum_;
  for (std::size_t b = 0; b < bin_count_.size(); ++b) {
    bin_count_[b] += other.bin_count_[b];
    bin_estimate_[b] += other.bin_estimate_[b];
    bin_outcome_[b] += other.bin_outcome_[b];
  }
}

CalibrationSummary CalibrationAccumulator::summary() const {
  CalibrationSummary summary;
  summary.count = count_;
  const auto n = static_cast<double>(count_);
  const std::size_t bins = bin_count_.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (count_ > 0) {
    summary.brier = squared_error_ / n;
    summary.mean_estimate = estimate_sum_ / n;
    summary.mean_outcome = outcome_sum_ / n;
  }
  for (std::size_t b = 0; b < bins; ++b) {
    CalibrationBin bin;
    bin.low = static_cast<double>(b) / static_cast<double>(bins);
    bin.high = static_cast<double>(b + 1) / static_cast<double>(bins);
    bin.count = bin_count_[b];
    bin.mean_estimate = bin.count ? bin_estimate_[b] / static_cast<double>(bin.count) : nan;
    bin.mean_outcome = bin.count ? bin_outcome_[b] / static_cast<double>(bin.count) : nan;
    if (bin.count) {
      summary.ece += static_cast<double>(bin.count) / n * std::abs(bin.mean_estimate - bin.mean_outcome);
    }
    summary.bins.push_back(bin);
  }
  return summary;
}

} // namespace hazsim
