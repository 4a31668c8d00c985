#pragma once
//! \file cross_validation.hpp
//! The K-fold estimate of a sensing likelihood (paper Eq. 12), shared by language and vision:
//! folds are unions of whole scenes, so no scene is in two folds; for each fold a model fitted on
//! the other K − 1 folds predicts the held-out fold; the confusion matrix of each fold is
//! normalised per true level, and the K matrices are averaged.

#include "hazsim/perception/likelihood_matrix.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace hazsim {

//! A deterministic partition of scenes into folds of balanced size.
struct SceneFolds {
  int count = 0;
  std::vector<int> fold_of_scene;          //!< −1 for scenes without items
  std::vector<std::size_t> items_per_fold;
};

//! Assigns scenes to `folds` folds: scenes in decreasing order of item count (ties: lower scene
//! index first), each to the fold with the fewest items so far (ties: lower fold index).
//! Throws UsageError when there are fewer non-empty scenes than folds, or folds < 2.
SceneFolds assign_scene_folds(std::span<const std::uint32_t> scene_of_item, std::size_t scene_count, int folds);

//! Predicts levels 1..5 for `held_out` items after fitting on `training` items (item indices).
//! Called concurrently for different folds: it must not share mutable state between calls.
using FoldPredictor =
    std::function<std::vector<int>(std::span<const std::size_t> training, std::span<const std::size_t> held_out)>;


struct CrossValidatedLikelihood {
  LikelihoodMatrix mean;                  //!< average over the folds in which each true level occurs
  std::vector<LikelihoodMatrix> per_fold; //!< a level absent from a fold has an all-zero column there
  std::vector<ConfusionCounts> counts;    //!< raw confusion counts per fold
  SceneFolds folds;
  //! Per item, the estimate of the model that did not see it (the fold model of the item's fold):
  //! what anything else fitted on these items must use to stay honest.
  std::vector<int> held_out_prediction;
};

//! Runs the K folds (in parallel, as OpenMP tasks: see parallel_tasks.hpp) and assembles the
//! likelihood. A true level that no fold contains gets a uniform column in `mean`.
CrossValidatedLikelihood cross_validate_likelihood(std::span<const std::uint32_t> scene_of_item,
                                                   std::size_t scene_count, std::span<const int> truth,
                                                   int folds, const FoldPredictor& predict);

//! A fold's confusion counts normalised per true level: l(i | d) = counts[i][d] / Σ_i counts[i][d];
//! a level without any count gets an all-zero column.
LikelihoodMatrix normalise_columns(const ConfusionCounts& counts);

//! The mean of per-fold likelihoods: column d averages, in fold order, the folds whose counts
//! contain level d; a level in none of them gets a uniform column. `left_out` (a fold index, or
//! −1 for none) is skipped: the likelihood as it would have been estimated without that fold.
LikelihoodMatrix mean_over_folds(const std::vector<LikelihoodMatrix>& per_fold,
                                 const std::vector<ConfusionCounts>& counts, int left_out = -1);

//! The likelihood of fixed predictions (no fitting): per-fold confusion of `predicted` vs
//! `truth`, averaged — what the vision likelihood is when the CNN's outputs are given.
CrossValidatedLikelihood cross_validate_fixed_predictions(std::span<const std::uint32_t> scene_of_item,
                                                          std::size_t scene_count, std::span<const int> truth,
                                                          std::span<const int> predicted, int folds);

} // namespace hazsim
