#include "hazsim/fusion/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {

DangerPosterior::DangerPosterior(const FusionSettings& settings) : floor_(settings.likelihood_floor) {
  if (!(floor_ > 0 && floor_ < 1)) {
    throw std::invalid_argument("fusion: the likelihood floor must lie in (0, 1)");
  }
  double total = 0;
  for (double p : settings.prior) {
    if (!(p > 0) || !std::isfinite(p)) {
      throw std::invalid_argument("fusion: every prior probability must be positive and finite");
    }
    total += p;
  }
  if (std::abs(total - 1.0) > 1e-9) {
    throw std::invalid_argument("fusion: the prior must sum to 1");
  }
  for (int d = 0; d < kDangerLevels; ++d) {
    log_weight_[static_cast<std::size_t>(d)] = std::log(settings.prior[static_cast<std::size_t>(d)]);
  }
}

void DangerPosterior::observe(const LikelihoodMatrix& likelihood, int estimate, double exponent) {
  if (!is_danger_level(estimate)) {
    throw std::invalid_argument("fusion: estimate outside 1..5");
  }
  if (!(exponent >= 0) || !std::isfinite(exponent)) {
    throw std::invalid_argument("fusion: a likelihood exponent must be finite and non-negative");
  }
  for (int d = 1; d <= kDangerLevels; ++d) {
    // 1.0 · x is x exactly, so the default exponent leaves the untempered posterior bit for bit.
    log_weight_[static_cast<std::size_t>(d - 1)] += exponent * std::log(std::max(likelihood(estimate, d), floor_));
  }
  ++observations_;
}

void DangerPosterior::observe_logs(const std::array<double, kDangerLevels>& log_row, double exponent) {
  if (!(exponent >= 0) || !std::isfinite(exponent)) {
    throw std::invalid_argument("fusion: a likelihood exponent must be finite and non-negative");
  }
  for (std::size_t d = 0; d < log_row.size(); ++d) {
    log_weight_[d] += exponent * log_row[d];
  }
  ++observations_;
}

FloorLogLikelihood::FloorLogLikelihood(const LikelihoodMatrix& likelihood, double floor) {
  for (int i = 1; i <= kDangerLevels; ++i) {
    for (int d = 1; d <= kDangerLevels; ++d) {
      rows_[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(d - 1)] =
          std::log(std::max(likelihood(i, d), floor));
    }
  }
}

DangerPmf DangerPosterior::pmf() const {
  // log-sum-exp: subtracting the largest log weight keeps every exponent ≤ 0.
  const double top = *std::max_element(log_weight_.begin(), log_weight_.end());
  DangerPmf pmf{};
  double total = 0;
  for (std::size_t d = 0; d < pmf.size(); ++d) {
    pmf[d] = std::exp(log_weight_[d] - top);
    total += pmf[d];
  }
  for (double& p : pmf) {
    p /= total;
  }
  return pmf;
}

int DangerPosterior::map_estimate() const {
  return static_cast<int>(std::max_element(log_weight_.begin(), log_weight_.end()) - log_weight_.begin()) + 1;
}

double survival_probability(const DangerPmf& pmf, int tau) {
  double survival = 0;
  for (int d = 1; d <= std::min(tau, kDangerLevels); ++d) {
    survival += pmf[static_cast<std::size_t>(d - 1)];
  }
  // A PMF's entries may sum to 1 + a few ulps; a probability above 1 would make a planner's
  // weight -log s negative (a negative cycle for a shortest-path search).
  return std::min(survival, 1.0);
}

int most_probable_level(const DangerPmf& pmf) {
  return static_cast<int>(std::max_element(pmf.begin(), pmf.end()) - pmf.begin()) + 1;
}

} // namespace hazsim
