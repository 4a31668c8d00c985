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

using WordSplit = std::array<std::uint32_t, kDangerLevels>; // how many words are predicted as each level

// Every way to split `words` words over the five predicted levels, at most most[d] at level d,
// level by level and fewest first (the order the outcomes are listed in).
void for_each_split(std::uint32_t words, const WordSplit& most, const std::function<void(const WordSplit&)>& each) {
  WordSplit drawn{};
  const std::function<void(std::size_t, std::uint32_t)> split = [&](std::size_t level, std::uint32_t left) {
    if (level + 1 == kDangerLevels) {
      if (left <= most[level]) {
        drawn[level] = left;
        each(drawn);
      }
      return;
    }
    for (std::uint32_t n = 0; n <= std::min(left, most[level]); ++n) {
      drawn[level] = n;
      split(level + 1, left - n);
    }
  };
  split(0, words);
}

// `posterior` with the words of a split fused, level by level.
DangerPosterior with_words(DangerPosterior posterior, const FloorLogLikelihood& logs, const WordSplit& drawn,
                           double exponent) {
  for (std::size_t d = 0; d < kDangerLevels; ++d) {
    for (std::uint32_t n = 0; n < drawn[d]; ++n) {
      posterior.observe_logs(logs.row(static_cast<int>(d) + 1), exponent);
    }
  }
  return posterior;
}

// VLt-k raises each word's likelihood to α_k; the other modalities to 1.
double words_exponent(const Modality& modality, const FusionTempering* tempering) {
  if (modality.tempered() && !tempering) {
    throw std::logic_error("ObservationModel: VLt-k needs the tempering exponents");
  }
  return modality.tempered() ? tempering->alpha_for(modality.words) : 1.0;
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
  const double exponent = words_exponent(modality, tempering_);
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
  for_each_split(words, available, [&](const WordSplit& drawn) {
    double log_ways = -log_subsets;
    for (std::size_t d = 0; d < kDangerLevels; ++d) {
      log_ways += log_choose(available[d], drawn[d]);
    }
    found.push_back(BeliefOutcome{with_words(seen, language_logs_, drawn, exponent).pmf(), std::exp(log_ways)});
  });
  return found;
}

std::vector<BeliefOutcome> ObservationModel::belief_model_outcomes(const Modality& modality, int level) const {
  if (level < 1 || level > kDangerLevels) {
    throw std::invalid_argument("ObservationModel::belief_model_outcomes: a level outside 1..5");
  }
  if (modality.knows_map()) {
    throw std::logic_error("ObservationModel::belief_model_outcomes: full-knowledge and the oracle observe nothing");
  }
  const double exponent = words_exponent(modality, tempering_);
  // (posterior so far, probability so far) for every y_V the model may show, then every multiset.
  std::vector<std::pair<DangerPosterior, double>> seen{{start_, 1.0}};
  if (modality.uses_vision()) {
    std::vector<std::pair<DangerPosterior, double>> each;
    for (int y = 1; y <= kDangerLevels; ++y) {
      DangerPosterior posterior = start_;
      posterior.observe_logs(vision_logs_.row(y));
      each.emplace_back(posterior, vision_likelihood_(y, level));
    }
    seen = std::move(each);
  }
  if (!modality.uses_language()) {
    std::vector<BeliefOutcome> found;
    for (const auto& [posterior, p] : seen) {
      found.push_back(BeliefOutcome{posterior.pmf(), p});
    }
    return found;
  }
  const auto words = static_cast<std::uint32_t>(modality.words);
  std::vector<BeliefOutcome> found;
  // Every multiset of k predictions: its multinomial probability, and the words fused by level.
  WordSplit any{};
  any.fill(words);
  for_each_split(words, any, [&](const WordSplit& drawn) {
    double log_p = std::lgamma(words + 1.0);
    for (std::size_t e = 0; e < kDangerLevels; ++e) {
      const double l = language_likelihood_(static_cast<int>(e) + 1, level);
      if (drawn[e] > 0 && l == 0) {
        return; // impossible under the model
      }
      log_p += drawn[e] > 0 ? drawn[e] * std::log(l) - std::lgamma(drawn[e] + 1.0) : 0.0;
    }
    for (const auto& [posterior, p] : seen) {
      found.push_back(BeliefOutcome{with_words(posterior, language_logs_, drawn, exponent).pmf(), p * std::exp(log_p)});
    }
  });
  return found;
}

} // namespace hazsim
