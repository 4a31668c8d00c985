#pragma once
//! \file reliability.hpp
//! How trustworthy the estimated survival ŝ = Σ_{d ≤ τ} b(d) is, per sensing modality (beyond the
//! paper). A planner weighs a vertex by ŝ, so ŝ should be *calibrated*: of the vertices believed to
//! be survived with chance 0.3, about 30 % should be. Over the test images:
//!
//! - the belief b is the fusion the missions make (DangerPosterior from the prior; y_V; the words
//!   said, raised to α_k for VLt-k), for the modalities `no-sensor` (b = the prior), `vision`,
//!   `L-1`, `VL-k` and `VLt-k` for the chosen k;
//! - the words: draw r of image i says the first k of one random order of its usable keywords from
//!   RandomStream(seed, reliability_words, r, i), so every modality of a draw hears the same words
//!   (an image short of words says all it has; VLt then uses α of the number said);
//! - the outcome: u from RandomStream(seed, reliability_outcome, r, i), the danger met is
//!   D = F⁻¹(u) from the image's true PMF as in a mission, and o_τ = [D ≤ τ] — the same u for
//!   every τ and every modality, so they are scored on the same outcomes;
//! - per modality and τ, and pooled over τ: the Brier score, the expected calibration error over
//!   equal-width bins (core/calibration.hpp), mean ŝ, mean o, and the mean true survival
//!   P_true(D ≤ τ). Images × draws are added in a fixed order: the same on any number of threads.

#include "hazsim/core/calibration.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/tables/test_images.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hazsim {

class Dataset;
struct LanguageCache;
struct VisionCache;

//! One test image as the reliability sees it.
struct ReliabilityImage {
  std::size_t image = 0;  //!< dataset index: keys its draws
  DangerPmf truth{};      //!< its normalised votes
  int vision = 0;         //!< y_V
  std::vector<int> words; //!< y_L of its usable keywords, in dataset order
};

//! Everything the measurement reads.
using ReliabilityInputs = TestImages<ReliabilityImage>;

//! The test images with their cached estimates; UsageError when one has no vision prediction.
ReliabilityInputs reliability_inputs(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language);

//! How it is measured.
struct ReliabilitySettings {
  std::vector<int> words{1, 2, 3, 5, 10}; //!< k of the VL-k and VLt-k rows (L-1 is always there)
  std::vector<int> taus{1, 2, 3, 4};       //!< τ
  int draws = 200;                         //!< R: draws of words and outcomes per image
  std::uint64_t seed = 1;
  int bins = 10;                           //!< of the ECE and the diagram
  FusionSettings fusion;                   //!< prior and likelihood floor
  std::string prior_name = "uniform";      //!< PriorSpec::name() of fusion.prior, for the record
  //! α_1 … α_K of tempered fusion: VLt-k rows for the k ≤ K. Empty: no VLt rows.
  std::vector<double> tempered_alpha;
};

//! One modality at one τ (or pooled over the τ).
struct ReliabilityRow {
  std::string modality;    //!< "no-sensor", "vision", "L-1", "VL-k", "VLt-k"
  int words = 0;           //!< words said (0 for no-sensor and vision)
  double alpha = 1;        //!< the words' exponent (α_k for VLt-k, else 1)
  int tau = 0;             //!< τ; 0 for the row pooled over every τ
  CalibrationSummary calibration;
  double mean_true = 0;    //!< mean P_true(D ≤ τ) over the same forecasts
};

//! The measurement.
struct ReliabilityTable {
  ReliabilitySettings settings;
  std::size_t images = 0;
  //! Per modality: its rows for each τ in order, then the pooled row.
  std::vector<ReliabilityRow> rows;
  std::vector<int> untempered_words; //!< k with no fitted α (k > K): no VLt-k row
  std::size_t images_short_of_words = 0; //!< images with fewer usable words than the largest k
};

//! Measures it; throws std::invalid_argument for settings out of range (no or non-positive word
//! counts, τ outside 1..5, draws or bins < 1, a bad exponent, prior or floor) or an estimate out
//! of range.
ReliabilityTable compute_reliability(const ReliabilityInputs& inputs, const ReliabilitySettings& settings);

} // namespace hazsim
