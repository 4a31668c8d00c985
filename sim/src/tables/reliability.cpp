#include "hazsim/tables/reliability.hpp"

#include "hazsim/core/parallel_tasks.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/fusion/tempering.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {
namespace {

enum class Belief { prior, vision, language, fused, tempered };

struct ModalitySpec {
  std::string name;
  Belief belief = Belief::prior;
  int words = 0;
};

std::vector<ModalitySpec> modalities(const ReliabilitySettings& settings, std::vector<int>& untempered) {
  std::vector<int> words;
  for (int k : settings.words) {
    if (std::find(words.begin(), words.end(), k) == words.end()) {
      words.push_back(k);
    }
  }
  std::vector<ModalitySpec> list{{"no-sensor", Belief::prior, 0}, {"vision", Belief::vision, 0},
                                 {"L-1", Belief::language, 1}};
  for (int k : words) {
    list.push_back({fmt::format("VL-{}", k), Belief::fused, k});
  }
  if (!settings.tempered_alpha.empty()) {
    for (int k : words) {
      if (static_cast<std::size_t>(k) <= settings.tempered_alpha.size()) {
        list.push_back({fmt::format("VLt-{}", k), Belief::tempered, k});
      } else {
        untempered.push_back(k);
      }
    }
  }
  return list;
}

void check(const ReliabilityInputs& inputs, const ReliabilitySettings& settings) {
  if (settings.words.empty() || std::any_of(settings.words.begin(), settings.words.end(), [](int k) { return k < 1; })) {
    throw std::invalid_argument("reliability: need word counts of at least 1");
  }
  if (settings.taus.empty() ||
      std::any_of(settings.taus.begin(), settings.taus.end(), [](int t) { return !is_danger_level(t); })) {
    throw std::invalid_argument("reliability: τ must lie in 1..5");
  }
  if (settings.draws < 1 || settings.bins < 1) {
    throw std::invalid_argument("reliability: need at least one draw and one bin");
  }
  if (std::any_of(settings.tempered_alpha.begin(), settings.tempered_alpha.end(),
                  [](double a) { return !(a > 0) || !std::isfinite(a); })) {
    throw std::invalid_argument("reliability: a tempering exponent must be positive and finite");
  }
  [[maybe_unused]] const DangerPosterior validated(settings.fusion); // a bad prior or floor fails here
  if (inputs.images.empty()) {
    throw std::invalid_argument("reliability: no images");
  }
  for (const ReliabilityImage& image : inputs.images) {
    if (!is_danger_level(image.vision) ||
        std::any_of(image.words.begin(), image.words.end(), [](int w) { return !is_danger_level(w); })) {
      throw std::invalid_argument("reliability: an estimate outside 1..5");
    }
  }
}

// The danger a mission meets with uniform u: D = 1 + #{d ∈ 1..4 : u ≥ F(d)} (semantics §3.5).
int danger_met(const DangerPmf& truth, double u) {
  int level = 1;
  double cumulative = 0;
  for (int d = 0; d + 1 < kDangerLevels; ++d) {
    cumulative += truth[static_cast<std::size_t>(d)];
    level += u >= cumulative ? 1 : 0;
  }
  return level;
}

DangerPmf belief_of(const ModalitySpec& modality, const ReliabilityInputs& inputs, const ReliabilitySettings& settings,
                    const ReliabilityImage& image, const std::vector<int>& said_in_order) {
  DangerPosterior posterior(settings.fusion);
  const auto said = std::min(static_cast<std::size_t>(modality.words), said_in_order.size());
  const std::span<const int> words(said_in_order.data(), said);
  switch (modality.belief) {
  case Belief::prior: break;
  case Belief::vision: posterior.observe(inputs.vision_likelihood, image.vision); break;
  case Belief::language: observe_tempered(posterior, inputs.vision_likelihood, 0, inputs.language_likelihood, words, 1.0); break;
  case Belief::fused:
    observe_tempered(posterior, inputs.vision_likelihood, image.vision, inputs.language_likelihood, words, 1.0);
    break;
  case Belief::tempered:
    observe_tempered(posterior, inputs.vision_likelihood, image.vision, inputs.language_likelihood, words,
                     said == 0 ? 1.0 : settings.tempered_alpha[said - 1]);
    break;
  }
  return posterior.pmf();
}

// The accumulators of one draw: [modality][τ index], the last τ index pooling every τ.
using DrawAccumulators = std::vector<std::vector<CalibrationAccumulator>>;

DrawAccumulators run_draw(const ReliabilityInputs& inputs, const ReliabilitySettings& settings,
                          const std::vector<ModalitySpec>& list, std::uint32_t most_words, std::uint64_t draw) {
  const std::size_t taus = settings.taus.size();
  DrawAccumulators accumulators(list.size(),
                                std::vector<CalibrationAccumulator>(taus + 1, CalibrationAccumulator(settings.bins)));
  std::vector<std::uint32_t> order;
  std::vector<int> said;
  for (const ReliabilityImage& image : inputs.images) {
    const auto available = static_cast<std::uint32_t>(image.words.size());
    RandomStream words(settings.seed, RandomPurpose::reliability_words, draw, image.image);
    sample_without_replacement(words, available, std::min(available, most_words), order);
    said.clear();
    for (std::uint32_t pick : order) {
      said.push_back(image.words[pick]);
    }
    RandomStream outcome(settings.seed, RandomPurpose::reliability_outcome, draw, image.image);
    const int danger = danger_met(image.truth, outcome.uniform());
    for (std::size_t m = 0; m < list.size(); ++m) {
      const DangerPmf belief = belief_of(list[m], inputs, settings, image, said);
      for (std::size_t t = 0; t < taus; ++t) {
        const int tau = settings.taus[t];
        const double estimate = survival_probability(belief, tau);
        accumulators[m][t].add(estimate, danger <= tau);
        accumulators[m][taus].add(estimate, danger <= tau);
      }
    }
  }
  return accumulators;
}

} // namespace

ReliabilityInputs reliability_inputs(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language) {
  return test_images<ReliabilityImage>(dataset, vision, language, "the reliability of ŝ", [&](std::size_t i, int y_v) {
    return ReliabilityImage{i, pmf_from_votes(dataset.images()[i].votes), y_v, {}};
  });
}

ReliabilityTable compute_reliability(const ReliabilityInputs& inputs, const ReliabilitySettings& settings) {
  check(inputs, settings);
  ReliabilityTable table;
  table.settings = settings;
  table.images = inputs.images.size();
  const std::vector<ModalitySpec> list = modalities(settings, table.untempered_words);
  const auto most_words = static_cast<std::uint32_t>(*std::max_element(settings.words.begin(), settings.words.end()));
  for (const ReliabilityImage& image : inputs.images) {
    table.images_short_of_words += image.words.size() < most_words ? 1 : 0;
  }

  const auto draws = static_cast<std::size_t>(settings.draws);
  std::vector<DrawAccumulators> per_draw(draws);
  run_tasks(draws, [&](std::size_t r) { per_draw[r] = run_draw(inputs, settings, list, most_words, r); });

  // The mean true survival per τ, pooled last; it depends on the images only.
  const std::size_t taus = settings.taus.size();
  std::vector<double> mean_true(taus + 1, 0.0);
  for (std::size_t t = 0; t < taus; ++t) {
    for (const ReliabilityImage& image : inputs.images) {
      mean_true[t] += survival_probability(image.truth, settings.taus[t]);
    }
    mean_true[t] /= static_cast<double>(inputs.images.size());
    mean_true[taus] += mean_true[t] / static_cast<double>(taus);
  }
  for (std::size_t m = 0; m < list.size(); ++m) {
    for (std::size_t t = 0; t <= taus; ++t) {
      CalibrationAccumulator total(settings.bins);
      for (const DrawAccumulators& draw : per_draw) { // in draw order
        total.merge(draw[m][t]);
      }
      const ModalitySpec& modality = list[m];
      const double alpha = modality.belief == Belief::tempered
                               ? settings.tempered_alpha[static_cast<std::size_t>(modality.words) - 1]
                               : 1.0;
      table.rows.push_back({modality.name, modality.words, alpha, t < taus ? settings.taus[t] : 0, total.summary(),
                            mean_true[t]});
    }
  }
  return table;
}

} // namespace hazsim
