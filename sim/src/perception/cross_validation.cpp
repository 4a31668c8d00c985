#include "hazsim/perception/cross_validation.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/parallel_tasks.hpp"

#include <algorithm>
#include <numeric>
#include <string>

namespace hazsim {

SceneFolds assign_scene_folds(std::span<const std::uint32_t> scene_of_item, std::size_t scene_count, int folds) {
  std::vector<std::size_t> items_per_scene(scene_count, 0);
  for (std::uint32_t scene : scene_of_item) {
    if (scene >= scene_count) {
      throw std::invalid_argument("assign_scene_folds: scene index out of range");
    }
    ++items_per_scene[scene];
  }
  std::vector<std::uint32_t> order;
  for (std::uint32_t s = 0; s < scene_count; ++s) {
    if (items_per_scene[s] > 0) {
      order.push_back(s);
    }
  }
  if (folds < 2 || static_cast<std::size_t>(folds) > order.size()) {
    throw UsageError("cannot make " + std::to_string(folds) + " scene folds from " +
                     std::to_string(order.size()) + " scenes (need 2 ≤ K ≤ scenes)");
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return items_per_scene[a] > items_per_scene[b]; });
  SceneFolds result;
  result.count = folds;
  result.fold_of_scene.assign(scene_count, -1);
  result.items_per_fold.assign(static_cast<std::size_t>(folds), 0);
  for (std::uint32_t scene : order) {
    const auto smallest = std::min_element(result.items_per_fold.begin(), result.items_per_fold.end());
    result.fold_of_scene[scene] = static_cast<int>(smallest - result.items_per_fold.begin());
    *smallest += items_per_scene[scene];
  }
  return result;
}

LikelihoodMatrix normalise_columns(const ConfusionCounts& counts) {
  LikelihoodMatrix matrix;
  for (int d = 1; d <= kDangerLevels; ++d) {
    std::size_t column_total = 0;
    for (int i = 1; i <= kDangerLevels; ++i) {
      column_total += counts[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(d - 1)];
    }
    for (int i = 1; i <= kDangerLevels; ++i) {
      const auto count = counts[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(d - 1)];
      matrix.at(i, d) = column_total ? static_cast<double>(count) / static_cast<double>(column_total) : 0.0;
    }
  }
  return matrix;
}

LikelihoodMatrix mean_over_folds(const std::vector<LikelihoodMatrix>& per_fold, const std::vector<ConfusionCounts>& counts,
                                 int left_out) {
  if (per_fold.size() != counts.size()) {
    throw std::invalid_argument("mean_over_folds: per-fold matrices and counts differ in number");
  }
  LikelihoodMatrix mean = LikelihoodMatrix::uniform();
  for (int d = 1; d <= kDangerLevels; ++d) {
    std::array<double, kDangerLevels> sum{};
    int folds_with_level = 0;
    for (std::size_t f = 0; f < per_fold.size(); ++f) {
      if (static_cast<int>(f) == left_out) {
        continue;
      }
      std::size_t column_total = 0;
      for (int i = 1; i <= kDangerLevels; ++i) {
        column_total += counts[f][static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(d - 1)];
      }
      if (column_total == 0) {
        continue;
      }
      ++folds_with_level;
      for (int i = 1; i <= kDangerLevels; ++i) {
        sum[static_cast<std::size_t>(i - 1)] += per_fold[f](i, d);
      }
    }
    if (folds_with_level > 0) {
      for (int i = 1; i <= kDangerLevels; ++i) {
        mean.at(i, d) = sum[static_cast<std::size_t>(i - 1)] / folds_with_level;
      }
    }
  }
  return mean;
}

CrossValidatedLikelihood cross_validate_likelihood(std::span<const std::uint32_t> scene_of_item,
                                                   std::size_t scene_count, std::span<const int> truth,
                                                   int folds, const FoldPredictor& predict) {
  if (truth.size() != scene_of_item.size()) {
    throw std::invalid_argument("cross_validate_likelihood: truth and scenes differ in length");
  }
  CrossValidatedLikelihood result;
  result.folds = assign_scene_folds(scene_of_item, scene_count, folds);
  const auto fold_count = static_cast<std::size_t>(folds);
  result.counts.assign(fold_count, ConfusionCounts{});
  result.held_out_prediction.assign(truth.size(), 0);
  // Folds are tasks, so that a cross-validation started inside other parallel work (beside the
  // final model's fit, say) shares that team's threads instead of running on one of them.
  run_tasks(fold_count, [&](std::size_t f) {
    std::vector<std::size_t> training, held_out;
    for (std::size_t item = 0; item < scene_of_item.size(); ++item) {
      (result.folds.fold_of_scene[scene_of_item[item]] == static_cast<int>(f) ? held_out : training).push_back(item);
    }
    const std::vector<int> predicted = predict(training, held_out);
    if (predicted.size() != held_out.size()) {
      throw std::logic_error("fold predictor returned the wrong number of predictions");
    }
    ConfusionCounts& counts = result.counts[f];
    for (std::size_t j = 0; j < held_out.size(); ++j) {
      const int estimate = predicted[j];
      const int level = truth[held_out[j]];
      if (!is_danger_level(estimate) || !is_danger_level(level)) {
        throw std::logic_error("fold predictor or truth outside 1..5");
      }
      ++counts[static_cast<std::size_t>(estimate - 1)][static_cast<std::size_t>(level - 1)];
      result.held_out_prediction[held_out[j]] = estimate; // each item is held out by one fold only
    }
  });
  for (const ConfusionCounts& counts : result.counts) {
    result.per_fold.push_back(normalise_columns(counts));
  }
  result.mean = mean_over_folds(result.per_fold, result.counts);
  return result;
}

CrossValidatedLikelihood cross_validate_fixed_predictions(std::span<const std::uint32_t> scene_of_item,
                                                          std::size_t scene_count, std::span<const int> truth,
                                                          std::span<const int> predicted, int folds) {
  if (predicted.size() != truth.size()) {
    throw std::invalid_argument("cross_validate_fixed_predictions: predictions and truth differ in length");
  }
  return cross_validate_likelihood(scene_of_item, scene_count, truth, folds,
                                   [&](std::span<const std::size_t>, std::span<const std::size_t> held_out) {
                                     std::vector<int> estimates;
                                     estimates.reserve(held_out.size());
                                     for (std::size_t item : held_out) {
                                       estimates.push_back(predicted[item]);
                                     }
                                     return estimates;
                                   });
}

} // namespace hazsim
