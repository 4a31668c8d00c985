#pragma once
//! \file tempering_fit.hpp
//! Fitting the exponents α_k of tempered fusion (tempering.hpp) by K-fold cross-validation over the
//! scenes of train+val, with nothing of the test set:
//!
//! - **Folds** are the language likelihood's (the cache records each train+val tuple's fold).
//!   For fold f, l_V and l_L are the means of the *other* folds' per-fold matrices
//!   (mean_over_folds with f left out): the likelihoods as they would have been estimated without
//!   fold f. The language cache stores those per-fold matrices; the vision predictions are fixed,
//!   so their per-fold confusion is recounted over the same scene folds.
//! - **Images** of fold f (those with a vision estimate and at least one usable word) say k of
//!   their usable keywords, drawn without replacement, R times each: draw r of image i is the first
//!   k of one random order from RandomStream(seed, tempering_fit, r, i), so the draws of different
//!   k are paired. Each word contributes its *out-of-fold* y_L (the estimate of the fold model that
//!   did not see it), never the final model's.
//! - **Score**: the cross-entropy −Σ_d p(d) log p_α(d | y_V, words) against the image's true vote
//!   PMF p — the expected log-loss when D ~ p — averaged over the folds' images and draws. It is
//!   convex in α (a log-sum-exp of functions affine in α, minus a linear term), so Brent's method
//!   on [α_min, α_max] finds its minimum.
//! - One α per k = 1 … K, K = min(K_max, the most usable words any fit image has); α_k is scored on
//!   the images with at least k words.
//!
//! The loss is evaluated from per-sample sums of log-likelihoods (log p(d) + log l̄_V and Σ log l̄_L)
//! rather than through DangerPosterior, for speed; the two agree up to rounding.

#include "hazsim/fusion/tempering.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/perception/likelihood_matrix.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <cstddef>
#include <vector>

namespace hazsim {

class Dataset;

//! One train+val image as the fit sees it.
struct TemperingImage {
  std::size_t image = 0;  //!< dataset index: keys its word draws
  int fold = 0;           //!< the fold holding its scene
  DangerPmf truth{};      //!< p: its normalised votes
  int vision = 0;         //!< y_V (1..5)
  std::vector<int> words; //!< out-of-fold y_L of its usable keywords, in dataset order
};

//! Everything the fit reads.
struct TemperingInputs {
  std::vector<TemperingImage> images;
  std::vector<LikelihoodMatrix> vision_likelihood;   //!< per fold f: l_V estimated without fold f
  std::vector<LikelihoodMatrix> language_likelihood; //!< per fold f: l_L estimated without fold f
  std::size_t images_without_vision = 0; //!< train+val images with words but no y_V: left out
  std::size_t images_without_words = 0;  //!< train+val images without a usable word: left out
};

//! The train+val images with their out-of-fold estimates and the leave-one-fold-out likelihoods.
//! InputError when the language cache holds no out-of-fold predictions or its folds do not fit.
TemperingInputs tempering_inputs(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language);

//! K for these inputs: min(settings.max_words, the most words of an image).
int tempering_word_limit(const TemperingInputs& inputs, const TemperingSettings& settings);

//! The mean log-loss of p_α with `words` words said, over the images with at least that many words
//! and every draw; throws std::invalid_argument when no image has that many.
double tempering_log_loss(const TemperingInputs& inputs, const TemperingSettings& settings, int words, double alpha);

//! Fits α_1 … α_K. Throws std::invalid_argument for settings out of range (max_words or draws < 1,
//! a bad α interval, prior or floor) or inputs whose folds do not match; UsageError when no image
//! has a usable word. The result is the same on any number of threads.
std::vector<TemperedWords> fit_tempering(const TemperingInputs& inputs, const TemperingSettings& settings);

} // namespace hazsim
