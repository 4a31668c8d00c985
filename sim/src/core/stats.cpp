#include "hazsim/core/stats.hpp"

#include <boost/math/distributions/binomial.hpp>

#include <algorithm>
#include <cmath>

namespace hazsim {

Interval wilson_interval(std::uint64_t successes, std::uint64_t n, double z) {
  if (n == 0) {
    return {0.0, 1.0};
  }
  const double trials = static_cast<double>(n);
  const double p = static_cast<double>(successes) / trials;
  const double z2 = z * z;
  const double centre = (p + z2 / (2 * trials)) / (1 + z2 / trials);
  const double half = z / (1 + z2 / trials) * std::sqrt(p * (1 - p) / trials + z2 / (4 * trials * trials));
  // At p = 0 or 1 one bound is exactly 0 or 1; rounding must not move it outside.
  return {successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == n ? 1.0 : std::min(1.0, centre + half)};
}

double mcnemar_exact_p(std::uint64_t only_cell, std::uint64_t only_baseline) {
  const std::uint64_t discordant = only_cell + only_baseline;
  if (discordant == 0) {
    return 1.0;
  }
  const boost::math::binomial_distribution<double> split(static_cast<double>(discordant), 0.5);
  const double tail = boost::math::cdf(split, static_cast<double>(std::min(only_cell, only_baseline)));
  return std::min(1.0, 2.0 * tail);
}

PairedComparison compare_paired(const PairedCounts& counts, double z) {
  PairedComparison comparison;
  const std::uint64_t n = counts.total();
  if (n == 0) {
    comparison.difference_interval = {-1.0, 1.0};
    return comparison;
  }
  const double trials = static_cast<double>(n);
  const double b = static_cast<double>(counts.only_cell);
  const double c = static_cast<double>(counts.only_baseline);
  comparison.difference = (b - c) / trials;
  const double variance = ((b + c) - (b - c) * (b - c) / trials) / (trials * trials);
  const double half = z * std::sqrt(std::max(0.0, variance));
  comparison.difference_interval = {std::max(-1.0, comparison.difference - half),
                                    std::min(1.0, comparison.difference + half)};
  comparison.mcnemar_p = mcnemar_exact_p(counts.only_cell, counts.only_baseline);
  return comparison;
}

MeanEstimate mean_with_interval(std::span<const double> values, double z) {
  MeanEstimate estimate;
  if (values.empty()) {
    return estimate;
  }
  double sum = 0;
  for (double v : values) {
    sum += v;
  }
  const double n = static_cast<double>(values.size());
  estimate.mean = sum / n;
  double squares = 0;
  for (double v : values) {
    squares += (v - estimate.mean) * (v - estimate.mean);
  }
  const double half = values.size() < 2 ? 0.0 : z * std::sqrt(squares / (n - 1) / n);
  estimate.interval = {estimate.mean - half, estimate.mean + half};
  return estimate;
}

std::optional<MeanEstimate> ratio_of_means(std::span<const double> a, std::span<const double> b, double z) {
  if (a.size() != b.size() || a.size() < 2) {
    return std::nullopt;
  }
  const double n = static_cast<double>(a.size());
  double sum_a = 0, sum_b = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sum_a += a[i];
    sum_b += b[i];
  }
  const double mean_a = sum_a / n, mean_b = sum_b / n;
  if (mean_b == 0) {
    return std::nullopt;
  }
  double var_a = 0, var_b = 0, cov = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    var_a += (a[i] - mean_a) * (a[i] - mean_a);
    var_b += (b[i] - mean_b) * (b[i] - mean_b);
    cov += (a[i] - mean_a) * (b[i] - mean_b);
  }
  // Variances of the means: sample (co)variances over n.
  var_a /= (n - 1) * n;
  var_b /= (n - 1) * n;
  cov /= (n - 1) * n;
  MeanEstimate ratio;
  ratio.mean = mean_a / mean_b;
  const double variance = (var_a - 2 * ratio.mean * cov + ratio.mean * ratio.mean * var_b) / (mean_b * mean_b);
  const double half = z * std::sqrt(std::max(variance, 0.0));
  ratio.interval = {ratio.mean - half, ratio.mean + half};
  return ratio;
}

} // namespace hazsim
