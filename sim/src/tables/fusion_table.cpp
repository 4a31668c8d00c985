#include "hazsim/tables/fusion_table.hpp"

#include "hazsim/fusion/tempering.hpp"

#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/core/parallel_tasks.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/vision/vision_cache.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {
namespace {

// Row order: vision, language, VL-1 … VL-M, then VLt-1 … VLt-T (T = tempered_rows).
constexpr std::size_t kVisionRow = 0, kLanguageRow = 1, kFirstFusedRow = 2;

std::size_t tempered_rows(const FusionTableSettings& settings) {
  return std::min(static_cast<std::size_t>(settings.max_words), settings.tempered_alpha.size());
}

// The estimates of one repeat: estimates[row][image].
struct RepeatEstimates {
  std::vector<std::vector<int>> estimates;
  std::size_t language_map_differs = 0;
};

RepeatEstimates run_repeat(const FusionTableInputs& inputs, const FusionTableSettings& settings, std::uint64_t repeat) {
  const auto max_words = static_cast<std::size_t>(settings.max_words);
  RepeatEstimates result;
  const std::size_t first_tempered_row = kFirstFusedRow + max_words;
  result.estimates.assign(first_tempered_row + tempered_rows(settings), std::vector<int>(inputs.images.size(), 0));
  for (std::size_t i = 0; i < inputs.images.size(); ++i) {
    const FusionTableImage& image = inputs.images[i];
    const auto available = static_cast<std::uint32_t>(image.words.size());
    RandomStream stream(settings.seed, RandomPurpose::fusion_table, repeat, image.image);
    const std::vector<std::uint32_t> order =
        sample_without_replacement(stream, available, std::min(available, static_cast<std::uint32_t>(max_words)));

    result.estimates[kVisionRow][i] = image.vision;
    DangerPosterior language_only(settings.fusion);
    if (!order.empty()) {
      const int word = image.words[order[0]];
      language_only.observe(inputs.language_likelihood, word);
      result.estimates[kLanguageRow][i] = word;
      result.language_map_differs += language_only.map_estimate() != word ? 1 : 0;
    } else {
      result.estimates[kLanguageRow][i] = language_only.map_estimate(); // nothing said: the prior's MAP
    }

    DangerPosterior fused(settings.fusion);
    fused.observe(inputs.vision_likelihood, image.vision);
    for (std::size_t m = 1; m <= max_words; ++m) {
      if (m <= order.size()) {
        fused.observe(inputs.language_likelihood, image.words[order[m - 1]]);
      }
      result.estimates[kFirstFusedRow + m - 1][i] = fused.map_estimate();
    }

    // VLt-m: the exponent belongs to the number of words fused, so each row starts afresh.
    std::vector<int> said;
    for (std::size_t m = 1; m <= tempered_rows(settings); ++m) {
      said.clear();
      for (std::size_t w = 0; w < std::min(m, order.size()); ++w) {
        said.push_back(image.words[order[w]]);
      }
      DangerPosterior tempered(settings.fusion);
      const double alpha = said.empty() ? 1.0 : settings.tempered_alpha[said.size() - 1];
      observe_tempered(tempered, inputs.vision_likelihood, image.vision, inputs.language_likelihood, said, alpha);
      result.estimates[first_tempered_row + m - 1][i] = tempered.map_estimate();
    }
  }
  return result;
}

DangerMetrics mean_of(const std::vector<DangerMetrics>& values) {
  DangerMetrics mean;
  for (const DangerMetrics& v : values) { // fixed order
    mean.top1 += v.top1;
    mean.rmse += v.rmse;
    mean.off_by_one += v.off_by_one;
  }
  const auto n = static_cast<double>(values.size());
  mean.count = values.front().count;
  mean.top1 /= n;
  mean.rmse /= n;
  mean.off_by_one /= n;
  return mean;
}

DangerMetrics sd_of(const std::vector<DangerMetrics>& values, const DangerMetrics& mean) {
  DangerMetrics sd;
  sd.count = mean.count;
  if (values.size() < 2) {
    return sd;
  }
  for (const DangerMetrics& v : values) {
    sd.top1 += (v.top1 - mean.top1) * (v.top1 - mean.top1);
    sd.rmse += (v.rmse - mean.rmse) * (v.rmse - mean.rmse);
    sd.off_by_one += (v.off_by_one - mean.off_by_one) * (v.off_by_one - mean.off_by_one);
  }
  const auto dof = static_cast<double>(values.size() - 1);
  sd.top1 = std::sqrt(sd.top1 / dof);
  sd.rmse = std::sqrt(sd.rmse / dof);
  sd.off_by_one = std::sqrt(sd.off_by_one / dof);
  return sd;
}

std::vector<FusionTableRow> empty_rows(const FusionTableInputs& inputs, const FusionTableSettings& settings) {
  std::vector<FusionTableRow> rows;
  rows.push_back({"vision", 0, 1.0, {}, {}, {}, 0});
  rows.push_back({"language", 1, 1.0, {}, {}, {}, 0});
  for (int m = 1; m <= settings.max_words; ++m) {
    rows.push_back({fmt::format("VL-{}", m), m, 1.0, {}, {}, {}, 0});
  }
  for (std::size_t m = 1; m <= tempered_rows(settings); ++m) {
    rows.push_back({fmt::format("VLt-{}", m), static_cast<int>(m), settings.tempered_alpha[m - 1], {}, {}, {}, 0});
  }
  for (FusionTableRow& row : rows) {
    for (const FusionTableImage& image : inputs.images) {
      row.images_short_of_words += image.words.size() < static_cast<std::size_t>(row.words) ? 1 : 0;
    }
  }
  return rows;
}

void check(const FusionTableInputs& inputs, const FusionTableSettings& settings) {
  if (settings.repeats < 1 || settings.max_words < 1) {
    throw std::invalid_argument("fusion table: need at least one repeat and one word");
  }
  if (std::any_of(settings.tempered_alpha.begin(), settings.tempered_alpha.end(),
                  [](double a) { return !(a > 0) || !std::isfinite(a); })) {
    throw std::invalid_argument("fusion table: a tempering exponent must be positive and finite");
  }
  if (inputs.images.empty()) {
    throw std::invalid_argument("fusion table: no images");
  }
  for (const FusionTableImage& image : inputs.images) {
    if (!is_danger_level(image.vision) || !is_danger_level(image.truth) ||
        std::any_of(image.words.begin(), image.words.end(), [](int w) { return !is_danger_level(w); })) {
      throw std::invalid_argument("fusion table: an estimate or truth outside 1..5");
    }
  }
}

} // namespace

FusionTable compute_fusion_table(const FusionTableInputs& inputs, const FusionTableSettings& settings) {
  check(inputs, settings);
  [[maybe_unused]] const DangerPosterior validated(settings.fusion); // a bad prior or floor fails before any work
  const auto repeats = static_cast<std::size_t>(settings.repeats);
  std::vector<RepeatEstimates> per_repeat(repeats);
  run_tasks(repeats, [&](std::size_t r) { per_repeat[r] = run_repeat(inputs, settings, r); });

  FusionTable table;
  table.settings = settings;
  table.images = inputs.images.size();
  table.rows = empty_rows(inputs, settings);
  std::vector<int> truth;
  for (const FusionTableImage& image : inputs.images) {
    truth.push_back(image.truth);
  }
  std::size_t language_differs = 0;
  for (const RepeatEstimates& repeat : per_repeat) {
    for (std::size_t row = 0; row < table.rows.size(); ++row) {
      table.rows[row].per_repeat.push_back(danger_metrics(repeat.estimates[row], truth));
    }
    language_differs += repeat.language_map_differs;
  }
  for (FusionTableRow& row : table.rows) {
    row.mean = mean_of(row.per_repeat);
    row.sd = sd_of(row.per_repeat, row.mean);
  }
  for (const FusionTableImage& image : inputs.images) {
    DangerPosterior vision_only(settings.fusion);
    vision_only.observe(inputs.vision_likelihood, image.vision);
    table.vision_map_differs += vision_only.map_estimate() != image.vision ? 1 : 0;
  }
  table.language_map_differs =
      static_cast<double>(language_differs) / static_cast<double>(repeats * inputs.images.size());
  return table;
}

FusionTableInputs fusion_table_inputs(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language) {
  return test_images<FusionTableImage>(dataset, vision, language, "the fusion table", [&](std::size_t i, int y_v) {
    return FusionTableImage{i, dataset.images()[i].mode, y_v, {}};
  });
}

} // namespace hazsim
