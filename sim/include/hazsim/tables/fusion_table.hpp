#pragma once
//! \file fusion_table.hpp
//! The paper's Table III, measured: danger estimates for the test images by vision alone, by
//! language alone (one word), and by vision fused with m words (VL-m, m = 1 … max_words) through
//! DangerPosterior (fusion.hpp), each scored against the image's D̃ with top-1, RMSE and off-by-1.
//!
//! - `vision` and `language` score the classifiers' own estimates y_V and y_L, as the paper's rows
//!   do (they repeat its Tables I and II); `VL-m` scores the MAP of the fused posterior.
//! - The simulated human says an image's *usable* keywords (LanguageCache::usable(): single words
//!   with a prediction). Each annotator's keyword is one tuple, so a word several annotators gave
//!   can be said more than once — as often as people used it for that image.
//! - Words are drawn without replacement. For repeat r and image i, one random order of the
//!   image's usable keywords is drawn from RandomStream(seed, fusion_table, r, i); VL-m says its
//!   first m words and `language` its first word, so the rows of one repeat are paired (VL-(m+1)
//!   adds one word to VL-m's). An image with fewer than m usable words says all it has (counted per
//!   row); one without any falls back to the prior's MAP in the `language` row.
//! - With exponents α_k of tempered fusion (tempering.hpp), rows VLt-1 … VLt-m follow: the MAP of
//!   l_V(y_V | d) · (Πₖ l_L(y_Lᵏ | d))^α · p(d) over the same words as VL-m, with α = α_n for the n
//!   words actually said (n < m for an image short of words). They add rows; the others are the
//!   same bit for bit with or without them.
//! - One draw of words over ~100 images is noisy, so the whole table is repeated R times; each row
//!   reports the mean and the sample standard deviation over the repeats. `vision` does not depend
//!   on the words (its sd is 0). Repeats run in parallel and are bit-identical on any thread count.

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/perception/metrics.hpp"
#include "hazsim/tables/test_images.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hazsim {

class Dataset;
struct LanguageCache;
struct VisionCache;

//! One test image as the table sees it.
struct FusionTableImage {
  std::size_t image = 0;  //!< its dataset index: keys its word draws
  int truth = 0;          //!< D̃
  int vision = 0;         //!< y_V
  std::vector<int> words; //!< y_L of each usable keyword, in dataset order
};

//! Everything the table reads: the test images and the two mean likelihoods.
using FusionTableInputs = TestImages<FusionTableImage>;

//! How the table is measured.
struct FusionTableSettings {
  int repeats = 200;        //!< R
  std::uint64_t seed = 1;   //!< of the word draws
  int max_words = 10;       //!< rows VL-1 … VL-max_words
  FusionSettings fusion;    //!< prior and likelihood floor
  //! α_1 … α_K of tempered fusion: rows VLt-1 … VLt-min(max_words, K). Empty: no VLt rows.
  std::vector<double> tempered_alpha;
};

//! One row: a modality over every repeat.
struct FusionTableRow {
  std::string modality;                  //!< "vision", "language", "VL-1", …, "VLt-1", …
  int words = 0;                         //!< words said (0 for vision)
  double alpha = 1;                      //!< the words' exponent: α_m for VLt-m, 1 otherwise
  std::vector<DangerMetrics> per_repeat; //!< one per repeat
  DangerMetrics mean;                    //!< over the repeats
  DangerMetrics sd;                      //!< sample standard deviation over the repeats (0 for R = 1)
  std::size_t images_short_of_words = 0; //!< images with fewer usable words than `words`
};

//! The measured table.
struct FusionTable {
  FusionTableSettings settings;
  std::size_t images = 0;
  std::vector<FusionTableRow> rows; //!< vision, language, VL-1 … VL-max_words, then any VLt-m
  //! Images whose vision-only MAP, argmax_d l_V(y_V | d) p(d), differs from y_V.
  std::size_t vision_map_differs = 0;
  //! Fraction of (repeat, image) draws whose one-word MAP differs from that word's y_L.
  double language_map_differs = 0;
};

//! Computes the table; throws std::invalid_argument for settings out of range (repeats < 1,
//! max_words < 1, an exponent that is not positive and finite) or an image without a vision
//! estimate.
FusionTable compute_fusion_table(const FusionTableInputs& inputs, const FusionTableSettings& settings);

//! The test images of the dataset with their cached estimates. Refuses (UsageError) when a test
//! image has no vision prediction. (That the caches were made from this dataset is the caller's
//! check: it knows their file names.)
FusionTableInputs fusion_table_inputs(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language);

} // namespace hazsim
