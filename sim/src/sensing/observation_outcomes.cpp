// ObservationModel::outcomes: the exact distribution of what observe() returns.

#include "hazsim/sensing/observation_model.hpp"

#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace hazsim {
namespace {

// log C(n, k) by lgamma: the hypergeometric's counts overflow integers for images with many words.
double log_choose(std::uint32_t n, std::uint32_t k) {
  return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
}

} // namespace

std::vector<BeliefOutcome> ObservationModel::outcomes(const Modality& modality, std::uint32_t pool_image) const {
  if (modality.knows_map() || modality.kind == ModalityKind::no_sensor) {
    return {BeliefOutcome{initial_belief(modality, pool_image), 1.0}};
  }
  const PoolImage& image = images_[pool_image];
  DangerPosterior seen = start_;
  if (modality.uses_vision() && image.vision != 0) {
    seen.observe_logs(vision_logs_.row(image.vision));
  }
  if (!modality.uses_language()) {
    return {BeliefOutcome{seen.pmf(), 1.0}};
  }
  if (modality.tempered() && !tempering_) {
    throw std::logic_error("ObservationModel: VLt-k needs the tempering exponents");
  }
  const double exponent = modality.tempered() ? tempering_->alpha_for(modality.words) : 1.0;
  // How many of the image's words are predicted as each level: the words drawn are a uniform
  // k-subset, so only how many of each prediction they hold matters.
  std::array<std::uint32_t, kDangerLevels> available{};
  for (std::uint32_t at = image.words_begin; at < image.words_end; ++at) {
    const int prediction = word_prediction_[at];
    if (prediction < 1 || prediction > kDangerLevels) {
      throw std::logic_error("ObservationModel::outcomes: a usable word without a prediction");
    }
    ++available[static_cast<std::size_t>(prediction - 1)];
  }
  const auto words = static_cast<std::uint32_t>(modality.words);
  const std::uint32_t total = image.words_end - image.words_begin;
  if (words > total) {
    throw std::logic_error("ObservationModel::outcomes: more words asked than the image has");
  }
  const double log_subsets = log_choose(total, words);
  std::vector<BeliefOutcome> found;
  std::array<std::uint32_t, kDangerLevels> drawn{};
  // Every way to split k words over the five predictions, level by level.
  const std::function<void(std::size_t, std::uint32_t)> split = [&](std::size_t level, std::uint32_t left) {
    if (level + 1 == kDangerLevels) {
      if (left > available[level]) {
        return;
      }
      drawn[level] = left;
      double log_ways = -log_subsets;
      DangerPosterior posterior = seen;
      for (std::size_t d = 0; d < kDangerLevels; ++d) {
        log_ways += log_choose(available[d], drawn[d]);
        for (std::uint32_t n = 0; n < drawn[d]; ++n) {
          posterior.observe_logs(language_logs_.row(static_cast<int>(d) + 1), exponent);
        }
      }
      found.push_back(BeliefOutcome{posterior.pmf(), std::exp(log_ways)});
      return;
    }
    for (std::uint32_t n = 0; n <= std::min(left, available[level]); ++n) {
      drawn[level] = n;
      split(level + 1, left - n);
    }
  };
  split(0, words);
  return found;
}

} // namespace hazsim
