#include "hazsim/tables/tempering_fit.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/parallel_tasks.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <boost/math/tools/minima.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hazsim {
namespace {

using LevelVector = std::array<double, kDangerLevels>;
// log l̄(i | d) = log max(l(i | d), floor), [estimate − 1][d − 1]: the floor before anything else,
// exactly as DangerPosterior applies it.
using LogLikelihood = std::array<LevelVector, kDangerLevels>;

LogLikelihood log_floored(const LikelihoodMatrix& likelihood, double floor) {
  LogLikelihood table{};
  for (int i = 1; i <= kDangerLevels; ++i) {
    for (int d = 1; d <= kDangerLevels; ++d) {
      table[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(d - 1)] = std::log(std::max(likelihood(i, d), floor));
    }
  }
  return table;
}

struct LogTables {
  std::vector<LogLikelihood> vision, language; // per fold
  LevelVector log_prior{};
};

LogTables log_tables(const TemperingInputs& inputs, const TemperingSettings& settings) {
  LogTables tables;
  for (const LikelihoodMatrix& l : inputs.vision_likelihood) {
    tables.vision.push_back(log_floored(l, settings.fusion.likelihood_floor));
  }
  for (const LikelihoodMatrix& l : inputs.language_likelihood) {
    tables.language.push_back(log_floored(l, settings.fusion.likelihood_floor));
  }
  for (std::size_t d = 0; d < tables.log_prior.size(); ++d) {
    tables.log_prior[d] = std::log(settings.fusion.prior[d]);
  }
  return tables;
}

// The scored samples of one k: per (image, draw) the untempered part log p(d) + log l̄_V(y_V | d),
// the words' Σ log l̄_L(y_L | d) that α multiplies, and the true PMF.
struct Samples {
  std::vector<LevelVector> base, words, truth;
  std::size_t images = 0;
};

Samples samples_for(const TemperingInputs& inputs, const TemperingSettings& settings, const LogTables& tables, int k) {
  Samples samples;
  const auto wanted = static_cast<std::uint32_t>(k);
  std::vector<std::uint32_t> order;
  for (const TemperingImage& image : inputs.images) {
    const auto available = static_cast<std::uint32_t>(image.words.size());
    if (available < wanted) {
      continue;
    }
    ++samples.images;
    const auto fold = static_cast<std::size_t>(image.fold);
    LevelVector base{};
    for (std::size_t d = 0; d < base.size(); ++d) {
      base[d] = tables.log_prior[d] + tables.vision[fold][static_cast<std::size_t>(image.vision - 1)][d];
    }
    for (int r = 0; r < settings.draws; ++r) {
      // The first k of one order per (draw, image): the draws of different k are paired.
      RandomStream stream(settings.seed, RandomPurpose::tempering_fit, static_cast<std::uint64_t>(r), image.image);
      sample_without_replacement(stream, available, wanted, order);
      LevelVector sum{};
      for (std::uint32_t pick : order) {
        const LevelVector& word = tables.language[fold][static_cast<std::size_t>(image.words[pick] - 1)];
        for (std::size_t d = 0; d < sum.size(); ++d) {
          sum[d] += word[d];
        }
      }
      samples.base.push_back(base);
      samples.words.push_back(sum);
      samples.truth.push_back(image.truth);
    }
  }
  return samples;
}

// Mean over the samples of −Σ_d p(d) log p_α(d), log p_α = z − logsumexp(z), z = base + α · words.
double mean_log_loss(const Samples& samples, double alpha) {
  double total = 0;
  for (std::size_t s = 0; s < samples.base.size(); ++s) {
    LevelVector z{};
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t d = 0; d < z.size(); ++d) {
      z[d] = samples.base[s][d] + alpha * samples.words[s][d];
      top = std::max(top, z[d]);
    }
    double sum = 0;
    for (double value : z) {
      sum += std::exp(value - top);
    }
    const double log_normaliser = top + std::log(sum);
    double loss = 0;
    for (std::size_t d = 0; d < z.size(); ++d) {
      const double p = samples.truth[s][d];
      if (p > 0) { // 0 · log q is 0, whatever q
        loss -= p * (z[d] - log_normaliser);
      }
    }
    total += loss;
  }
  return total / static_cast<double>(samples.base.size());
}

void check(const TemperingInputs& inputs, const TemperingSettings& settings) {
  if (settings.max_words < 1 || settings.draws < 1) {
    throw std::invalid_argument("tempering fit: need at least one word and one draw");
  }
  if (!(settings.alpha_min > 0 && settings.alpha_min < settings.alpha_max && std::isfinite(settings.alpha_max))) {
    throw std::invalid_argument("tempering fit: the α interval must be 0 < α_min < α_max < ∞");
  }
  [[maybe_unused]] const DangerPosterior validated(settings.fusion); // a bad prior or floor fails here
  const std::size_t folds = inputs.language_likelihood.size();
  if (folds == 0 || inputs.vision_likelihood.size() != folds) {
    throw std::invalid_argument("tempering fit: one vision and one language likelihood per fold are needed");
  }
  for (const TemperingImage& image : inputs.images) {
    if (image.fold < 0 || static_cast<std::size_t>(image.fold) >= folds || !is_danger_level(image.vision) ||
        std::any_of(image.words.begin(), image.words.end(), [](int w) { return !is_danger_level(w); })) {
      throw std::invalid_argument("tempering fit: an image's fold or estimate is out of range");
    }
  }
}

} // namespace

TemperingInputs tempering_inputs(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language) {
  const auto folds = static_cast<int>(language.likelihood.per_fold.size());
  const std::string origin = "language cache (" + language.provenance.inputs_key.substr(0, 12) + "…)";
  if (language.cv_prediction.size() != dataset.keywords().size() || folds < 2) {
    throw InputError(origin, "keywords/cv_prediction",
                     "no out-of-fold predictions for this dataset: rebuild with `hazsim perceive language`");
  }
  // A scene's fold, from its tuples (the cross-validation holds whole scenes out).
  std::vector<int> fold_of_scene(dataset.scenes().size(), -1);
  for (std::size_t k = 0; k < dataset.keywords().size(); ++k) {
    const std::int32_t fold = language.cv_fold[k];
    if (fold < 0) {
      continue;
    }
    const std::uint32_t scene = dataset.images()[dataset.keywords()[k].image].scene_index;
    if (fold_of_scene[scene] != -1 && fold_of_scene[scene] != fold) {
      throw InputError(origin, "keywords/cv_fold",
                       fmt::format("row {}: scene {} is in folds {} and {}; folds must hold whole scenes", k,
                                   dataset.scenes()[scene].id(), fold_of_scene[scene], fold));
    }
    fold_of_scene[scene] = fold;
  }

  TemperingInputs inputs;
  std::vector<ConfusionCounts> vision_counts(static_cast<std::size_t>(folds), ConfusionCounts{});
  const KeywordTuple* first_keyword = dataset.keywords().data();
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    const Image& source = dataset.images()[i];
    const int fold = fold_of_scene[source.scene_index];
    if (source.split == Split::test || fold < 0) {
      if (source.split != Split::test) {
        ++inputs.images_without_words; // its whole scene says no usable word
      }
      continue;
    }
    const int y_v = vision.prediction[i];
    if (y_v != 0) {
      // The vision estimates are fixed, so l_V's folds are the same scene folds recounted.
      ++vision_counts[static_cast<std::size_t>(fold)][static_cast<std::size_t>(y_v - 1)]
                     [static_cast<std::size_t>(source.mode - 1)];
    }
    TemperingImage image{i, fold, pmf_from_votes(source.votes), y_v, {}};
    for (const KeywordTuple& tuple : dataset.keywords_of(i)) {
      const auto k = static_cast<std::size_t>(&tuple - first_keyword);
      if (language.usable(k) && language.cv_prediction[k] != 0) {
        image.words.push_back(language.cv_prediction[k]);
      }
    }
    if (image.words.empty()) {
      ++inputs.images_without_words;
    } else if (y_v == 0) {
      ++inputs.images_without_vision;
    } else {
      inputs.images.push_back(std::move(image));
    }
  }
  std::vector<LikelihoodMatrix> vision_per_fold;
  for (const ConfusionCounts& counts : vision_counts) {
    vision_per_fold.push_back(normalise_columns(counts));
  }
  for (int f = 0; f < folds; ++f) {
    inputs.vision_likelihood.push_back(mean_over_folds(vision_per_fold, vision_counts, f));
    inputs.language_likelihood.push_back(mean_over_folds(language.likelihood.per_fold, language.likelihood.counts, f));
  }
  return inputs;
}

int tempering_word_limit(const TemperingInputs& inputs, const TemperingSettings& settings) {
  std::size_t most = 0;
  for (const TemperingImage& image : inputs.images) {
    most = std::max(most, image.words.size());
  }
  return static_cast<int>(std::min(most, static_cast<std::size_t>(std::max(settings.max_words, 0))));
}

double tempering_log_loss(const TemperingInputs& inputs, const TemperingSettings& settings, int words, double alpha) {
  check(inputs, settings);
  if (words < 1) {
    throw std::invalid_argument("tempering log-loss: need at least one word");
  }
  const Samples samples = samples_for(inputs, settings, log_tables(inputs, settings), words);
  if (samples.base.empty()) {
    throw std::invalid_argument(fmt::format("tempering log-loss: no image has {} words", words));
  }
  return mean_log_loss(samples, alpha);
}

std::vector<TemperedWords> fit_tempering(const TemperingInputs& inputs, const TemperingSettings& settings) {
  check(inputs, settings);
  const int limit = tempering_word_limit(inputs, settings);
  if (limit < 1) {
    throw UsageError("tempering fit: no train+val image has a vision estimate and a usable word");
  }
  const LogTables tables = log_tables(inputs, settings);
  const auto count = static_cast<std::size_t>(limit);
  std::vector<TemperedWords> rows(count);
  // Every k is fitted on its own, serially inside: the result does not depend on the threads.
  run_tasks(count, [&](std::size_t slot) {
    const int k = static_cast<int>(slot) + 1;
    const Samples samples = samples_for(inputs, settings, tables, k);
    constexpr int kBits = 30;              // α to about 1e-9 relative: far below the draws' noise
    std::uintmax_t iterations = 200;
    const auto [alpha, loss] = boost::math::tools::brent_find_minima(
        [&](double a) { return mean_log_loss(samples, a); }, settings.alpha_min, settings.alpha_max, kBits,
        iterations);
    rows[slot] = TemperedWords{k, alpha, loss, mean_log_loss(samples, 1.0), samples.images, samples.base.size()};
  });
  return rows;
}

} // namespace hazsim
