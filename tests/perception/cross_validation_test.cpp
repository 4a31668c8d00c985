#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/core/error.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <set>

namespace hazsim {
namespace {

TEST(SceneFolds, NeverSplitASceneAndBalanceSizes) {
  // 10 scenes with 1..10 items: 55 items into 3 folds of 18–19.
  std::vector<std::uint32_t> scene_of_item;
  for (std::uint32_t s = 0; s < 10; ++s) {
    scene_of_item.insert(scene_of_item.end(), s + 1, s);
  }
  const SceneFolds folds = assign_scene_folds(scene_of_item, 10, 3);
  EXPECT_EQ(std::accumulate(folds.items_per_fold.begin(), folds.items_per_fold.end(), std::size_t{0}), 55u);
  for (std::size_t size : folds.items_per_fold) {
    EXPECT_GE(size, 18u);
    EXPECT_LE(size, 19u);
  }
  for (int f : folds.fold_of_scene) {
    EXPECT_TRUE(f >= 0 && f < 3);
  }
  // Deterministic: the same input gives the same assignment.
  EXPECT_EQ(assign_scene_folds(scene_of_item, 10, 3).fold_of_scene, folds.fold_of_scene);
}

TEST(SceneFolds, RefuseMoreFoldsThanScenes) {
  const std::vector<std::uint32_t> scene_of_item{0, 0, 1, 3};
  EXPECT_THROW(assign_scene_folds(scene_of_item, 4, 4), UsageError); // scene 2 is empty
  EXPECT_NO_THROW(assign_scene_folds(scene_of_item, 4, 3));
  EXPECT_THROW(assign_scene_folds(scene_of_item, 4, 1), UsageError);
}

TEST(CrossValidation, HeldOutItemsAreExactlyOneFoldsScenes) {
  std::vector<std::uint32_t> scene_of_item;
  std::vector<int> truth;
  for (std::uint32_t s = 0; s < 12; ++s) {
    for (int j = 0; j < 5; ++j) {
      scene_of_item.push_back(s);
      truth.push_back(j + 1);
    }
  }
  const auto result = cross_validate_likelihood(
      scene_of_item, 12, truth, 4, [&](std::span<const std::size_t> training, std::span<const std::size_t> held_out) {
        std::set<std::uint32_t> training_scenes, held_out_scenes;
        for (auto i : training) training_scenes.insert(scene_of_item[i]);
        for (auto i : held_out) held_out_scenes.insert(scene_of_item[i]);
        for (auto s : held_out_scenes) {
          EXPECT_EQ(training_scenes.count(s), 0u) << "scene " << s << " is on both sides";
        }
        EXPECT_EQ(training.size() + held_out.size(), scene_of_item.size());
        return std::vector<int>(held_out.size(), 3);
      });
  // Always predicting 3: l(3 | d) = 1 for every d; columns sum to 1.
  EXPECT_TRUE(result.mean.is_column_stochastic());
  for (int d = 1; d <= 5; ++d) {
    EXPECT_DOUBLE_EQ(result.mean(3, d), 1.0);
  }
  EXPECT_EQ(result.per_fold.size(), 4u);
}

TEST(CrossValidation, FixedPredictionsAverageThePerFoldConfusion) {
  // Two scenes, two folds. Scene 0: truths 1,1 predicted 1,2. Scene 1: truths 1,2 predicted 1,2.
  const std::vector<std::uint32_t> scene_of_item{0, 0, 1, 1};
  const std::vector<int> truth{1, 1, 1, 2};
  const std::vector<int> predicted{1, 2, 1, 2};
  const auto result = cross_validate_fixed_predictions(scene_of_item, 2, truth, predicted, 2);
  // Fold with scene 0: l(1|1) = 1/2, l(2|1) = 1/2. Fold with scene 1: l(1|1) = 1, l(2|2) = 1.
  EXPECT_DOUBLE_EQ(result.mean(1, 1), 0.75);
  EXPECT_DOUBLE_EQ(result.mean(2, 1), 0.25);
  EXPECT_DOUBLE_EQ(result.mean(2, 2), 1.0); // level 2 occurs in one fold only
  EXPECT_DOUBLE_EQ(result.mean(1, 4), 0.2); // level 4 occurs nowhere: uniform
  EXPECT_TRUE(result.mean.is_column_stochastic());
}

TEST(CrossValidation, PredictorErrorsPropagate) {
  const std::vector<std::uint32_t> scene_of_item{0, 1};
  const std::vector<int> truth{1, 2};
  EXPECT_THROW(cross_validate_likelihood(scene_of_item, 2, truth, 2,
                                         [](auto, auto) -> std::vector<int> { throw std::runtime_error("x"); }),
               std::runtime_error);
  EXPECT_THROW(cross_validate_likelihood(scene_of_item, 2, truth, 2, [](auto, auto) { return std::vector<int>{7}; }),
               std::logic_error);
}

TEST(CrossValidation, RecordsEachItemsOutOfFoldPrediction) {
  // The predictor answers with the number of its training items mod 5, plus 1: each item's
  // recorded estimate must be its own fold's answer.
  std::vector<std::uint32_t> scene_of_item;
  std::vector<int> truth;
  for (std::uint32_t s = 0; s < 6; ++s) {
    for (std::uint32_t j = 0; j <= s; ++j) {
      scene_of_item.push_back(s);
      truth.push_back(1 + static_cast<int>(j % 5));
    }
  }
  const auto result = cross_validate_likelihood(scene_of_item, 6, truth, 3,
                                                [](std::span<const std::size_t> training, std::span<const std::size_t> held_out) {
                                                  return std::vector<int>(held_out.size(), 1 + static_cast<int>(training.size() % 5));
                                                });
  ASSERT_EQ(result.held_out_prediction.size(), scene_of_item.size());
  for (std::size_t item = 0; item < scene_of_item.size(); ++item) {
    const int fold = result.folds.fold_of_scene[scene_of_item[item]];
    const std::size_t training = scene_of_item.size() - result.folds.items_per_fold[static_cast<std::size_t>(fold)];
    EXPECT_EQ(result.held_out_prediction[item], 1 + static_cast<int>(training % 5)) << item;
  }
}

TEST(CrossValidation, LeavingAFoldOutAveragesTheOthers) {
  // Three scenes = three folds; truth 1 everywhere, scene s predicts s + 1 for its items.
  const std::vector<std::uint32_t> scene_of_item{0, 1, 1, 2};
  const std::vector<int> truth{1, 1, 1, 2};
  const std::vector<int> predicted{1, 2, 2, 3};
  const auto result = cross_validate_fixed_predictions(scene_of_item, 3, truth, predicted, 3);
  EXPECT_EQ(mean_over_folds(result.per_fold, result.counts).row_major(), result.mean.row_major());
  EXPECT_EQ(mean_over_folds(result.per_fold, result.counts, -1).row_major(), result.mean.row_major());
  const int fold_of_scene0 = result.folds.fold_of_scene[0];
  const LikelihoodMatrix without = mean_over_folds(result.per_fold, result.counts, fold_of_scene0);
  EXPECT_DOUBLE_EQ(without(1, 1), 0.0); // only scene 0 predicted 1 for truth 1
  EXPECT_DOUBLE_EQ(without(2, 1), 1.0); // scene 1 remains for level 1 (scene 2 has none)
  EXPECT_DOUBLE_EQ(result.mean(1, 1), 0.5);
  // Level 2 lives in scene 2 only: leaving its fold out gives a uniform column.
  const LikelihoodMatrix without_two = mean_over_folds(result.per_fold, result.counts, result.folds.fold_of_scene[2]);
  EXPECT_DOUBLE_EQ(without_two(3, 2), 0.2);
  EXPECT_EQ(normalise_columns(result.counts[0]).row_major(), result.per_fold[0].row_major());
}

} // namespace
} // namespace hazsim
