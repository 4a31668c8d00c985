#include "hazsim/vision/vision_surrogate.hpp"

#include "hazsim/core/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace hazsim {
namespace {

double standard_normal_cdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

std::array<double, kDangerLevels> log_of(const DangerPmf& pmf) {
  std::array<double, kDangerLevels> logs{};
  std::transform(pmf.begin(), pmf.end(), logs.begin(), [](double p) { return std::log(p); });
  return logs;
}

} // namespace

DangerPmf surrogate_confidence(const std::array<double, kDangerLevels>& logits, double temperature) {
  const double top = *std::max_element(logits.begin(), logits.end());
  DangerPmf pmf{};
  double total = 0;
  for (std::size_t d = 0; d < pmf.size(); ++d) {
    pmf[d] = std::exp((logits[d] - top) / temperature);
    total += pmf[d];
  }
  for (double& p : pmf) {
    p /= total;
  }
  return pmf;
}

void SurrogateParameters::validate() const {
  if (!(noise_sd > 0) || !std::isfinite(noise_sd)) {
    throw std::invalid_argument("surrogate: the noise σ must be positive and finite");
  }
  if (!(lapse_rate >= 0 && lapse_rate <= 1)) {
    throw std::invalid_argument("surrogate: the lapse rate ρ must lie in [0, 1]");
  }
  if (!(temperature > 0) || !std::isfinite(temperature)) {
    throw std::invalid_argument("surrogate: the temperature T must be positive and finite");
  }
  if (!(smoothing > 0) || !std::isfinite(smoothing)) {
    throw std::invalid_argument("surrogate: the smoothing α must be positive and finite");
  }
}

DangerPmf smoothed_vote_pmf(const DangerVotes& votes, double smoothing) {
  const double total = std::accumulate(votes.begin(), votes.end(), 0.0) + kDangerLevels * smoothing;
  DangerPmf pmf{};
  for (std::size_t d = 0; d < pmf.size(); ++d) {
    pmf[d] = (votes[d] + smoothing) / total;
  }
  return pmf;
}

std::array<double, kDangerLevels> surrogate_logits(const DangerVotes& votes, const SurrogateParameters& parameters,
                                                   std::uint64_t seed, std::uint64_t image, bool& lapsed) {
  parameters.validate();
  RandomStream stream(seed, RandomPurpose::vision_surrogate, image);
  lapsed = stream.uniform() < parameters.lapse_rate;
  const auto signal = log_of(smoothed_vote_pmf(votes, parameters.smoothing));
  std::array<double, kDangerLevels> logits{};
  for (std::size_t d = 0; d < logits.size(); ++d) {
    logits[d] = (lapsed ? 0.0 : signal[d]) + parameters.noise_sd * stream.normal();
  }
  return logits;
}

SurrogateOutput surrogate_output(const DangerVotes& votes, const SurrogateParameters& parameters, std::uint64_t seed,
                                 std::uint64_t image) {
  SurrogateOutput output;
  const auto logits = surrogate_logits(votes, parameters, seed, image, output.lapsed);
  output.level = static_cast<int>(std::max_element(logits.begin(), logits.end()) - logits.begin()) + 1;
  output.confidence = surrogate_confidence(logits, parameters.temperature);
  return output;
}

DangerPmf surrogate_level_distribution(const DangerVotes& votes, const SurrogateParameters& parameters,
                                       const GaussHermiteRule& rule) {
  parameters.validate();
  const auto signal = log_of(smoothed_vote_pmf(votes, parameters.smoothing));
  DangerPmf distribution{};
  for (std::size_t k = 0; k < distribution.size(); ++k) {
    double wins = 0;
    for (std::size_t q = 0; q < rule.nodes.size(); ++q) {
      double product = 1;
      for (std::size_t j = 0; j < distribution.size(); ++j) {
        if (j != k) {
          product *= standard_normal_cdf((signal[k] - signal[j]) / parameters.noise_sd + rule.nodes[q]);
        }
      }
      wins += rule.weights[q] * product;
    }
    distribution[k] = (1 - parameters.lapse_rate) * wins + parameters.lapse_rate / kDangerLevels;
  }
  return distribution;
}

} // namespace hazsim
