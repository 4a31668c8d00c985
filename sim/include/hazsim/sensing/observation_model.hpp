#pragma once
//! \file observation_model.hpp
//! What each sensing modality tells the team about a vertex showing a given image
//! (docs/semantics.md §3.3): the perception caches' estimates, fused into a belief with
//! DangerPosterior — the one fusion implementation — starting from the uniform prior.
//!
//! The model holds only the images that can appear on the map (the segments' pools), indexed
//! 0..n−1 ("pool images"), each with its true PMF p_j, its ground-truth level, the CNN's y_V and
//! the predictions y_L of the keywords a simulated human may say (the language cache's usable
//! single words, in the dataset's order).

#include "hazsim/core/danger.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/fusion/belief_outcome.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/fusion/tempering.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/sensing/observation_detail.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/sensing/modality.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

//! One image that can appear at a vertex.
struct PoolImage {
  std::uint32_t dataset_index = 0;
  DangerPmf truth{};                        //!< p_j: the normalised votes
  std::array<double, kDangerLevels - 1> cdf{}; //!< P(D ≤ d) for d = 1..4 (level 5 takes the rest)
  int mode = 0;                             //!< ground-truth level D̃ (the dataset's mode)
  int vision = 0;                           //!< y_V, 0 without a vision cache or prediction
  std::uint32_t words_begin = 0, words_end = 0; //!< its usable keywords in the word tables
};

class ObservationModel {
public:
  //! `images` are dataset image indices (the pools' union). Either cache may be null when no
  //! modality needs it, and `tempering` when no modality is VLt-k. Nothing is checked here beyond
  //! consistency; see Experiment.
  ObservationModel(const Dataset& dataset, const LanguageCache* language, const VisionCache* vision,
                   std::span<const std::uint32_t> images, const FusionSettings& fusion,
                   const FusionTempering* tempering = nullptr);

  std::size_t image_count() const { return images_.size(); }
  const PoolImage& image(std::uint32_t pool_image) const { return images_[pool_image]; }
  //! Number of keywords a human may say about the image.
  std::uint32_t word_count(std::uint32_t pool_image) const {
    return images_[pool_image].words_end - images_[pool_image].words_begin;
  }
  bool has_vision() const { return has_vision_; }
  bool has_language() const { return has_language_; }

  //! The belief about a vertex showing `pool_image`, observed once with `modality` (not
  //! full-knowledge or oracle, which know_map()). Keywords are drawn without replacement from
  //! `words`, so L-k's words are the first k of L-m's for m > k and VL-k says L-k's words.
  DangerPmf observe(const Modality& modality, std::uint32_t pool_image, RandomStream& words,
                    std::vector<std::uint32_t>& scratch, ObservationDetail* detail = nullptr) const;
  //! The same with the words already drawn: `said` holds at least the modality's k indices into
  //! the image's words (sample_without_replacement's order), of which the first k are used.
  DangerPmf observe(const Modality& modality, std::uint32_t pool_image, std::span<const std::uint32_t> said,
                    ObservationDetail* detail = nullptr) const;

  //! Every belief observe() may return for `pool_image`, each once, with its probability: vision's
  //! one (y_V is fixed per image); with words, one per multiset of the k words' predictions y_L,
  //! whose probability is the multivariate hypergeometric of drawing k of the image's words
  //! without replacement (the order of the words does not change the fused belief). For no-sensor,
  //! full-knowledge and the oracle: the one initial_belief(). Beliefs are fused in the order of the
  //! predictions' levels, so they may differ from observe()'s in the last bits.
  std::vector<BeliefOutcome> outcomes(const Modality& modality, std::uint32_t pool_image) const;

  //! The same in the team's own belief model (docs/semantics.md §4, "The planning limit"): a
  //! vertex of danger level `level` (1 … 5) shows y_V with probability l_V(y_V | level) and each
  //! of k words a y_L with probability l_L(y_L | level), independently (the likelihoods the fusion
  //! multiplies, before their floor); one outcome per (y_V, multiset of y_L), with the belief
  //! fused from it.
  std::vector<BeliefOutcome> belief_model_outcomes(const Modality& modality, int level) const;

  //! The belief the modality starts from at a vertex: the uniform prior, or for full-knowledge
  //! δ(mode) and for the oracle p_j.
  DangerPmf initial_belief(const Modality& modality, std::uint32_t pool_image) const;

  //! The danger D_j drawn with uniform u ∈ [0, 1) from the image's true PMF (inverse CDF).
  int draw_danger(std::uint32_t pool_image, double u) const;

  const FusionSettings& fusion() const { return fusion_; }

private:
  std::vector<PoolImage> images_;
  std::vector<std::int8_t> word_prediction_;
  std::vector<std::uint32_t> word_keyword_;
  LikelihoodMatrix vision_likelihood_, language_likelihood_; // l_V and l_L, for the belief model
  FloorLogLikelihood vision_logs_;   // log max(l_V, floor), taken once
  FloorLogLikelihood language_logs_; // log max(l_L, floor)
  bool has_vision_ = false;
  bool has_language_ = false;
  FusionSettings fusion_;
  const FusionTempering* tempering_ = nullptr;
  DangerPosterior start_; // the prior, its logs taken once; every observation starts from a copy
  DangerPmf prior_{};
};

} // namespace hazsim
