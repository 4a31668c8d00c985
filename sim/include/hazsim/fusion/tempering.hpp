#pragma once
//! \file tempering.hpp
//! Tempered fusion: the exponents α_k of
//!   p_α(d | y_V, y_L¹ … y_Lᵏ) ∝ l_V(y_V | d) · (Πₖ l_L(y_Lᵏ | d))^α_k · p(d),
//! one per number of words k, and the versioned file that holds them (`hazsim-fusion-tempering`,
//! docs/data-formats.md).
//!
//! Why: Bayes' rule with a product of word likelihoods assumes the words are independent given the
//! danger, but the k words said about one image come from annotators looking at that same image,
//! so they share much of their evidence. The product then counts that evidence several times and
//! the posterior is too sure of itself. Raising the words' joint likelihood to a power α ≤ 1 — a
//! "power" or "tempered" likelihood, the device of generalised (Gibbs) posteriors and of
//! calibrated Bayesian updating under model misspecification — keeps the direction of the
//! evidence and shrinks its weight. α is not derived: it is fitted by K-fold cross-validation on
//! train+val to minimise the log-loss of the posterior (tempering_fit.hpp), separately for every
//! k, because how much the words overlap depends on how many are said. α = 1 is plain fusion.
//!
//! The mission side reads a file with FusionTempering::load and asks alpha_for(k).

#include "hazsim/core/danger.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/io/provenance.hpp"
#include "hazsim/perception/cache_sources.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! How the exponents are fitted (recorded in the file and in its inputs key).
struct TemperingSettings {
  int max_words = 20;       //!< K_max: fit α_1 … α_K, K = min(K_max, most usable words of a fit image)
  int draws = 50;           //!< R: word draws per image
  std::uint64_t seed = 1;   //!< of the word draws, RandomStream(seed, tempering_fit, draw, image)
  FusionSettings fusion;    //!< prior and likelihood floor the posterior is scored with
  std::string prior_name = "uniform"; //!< PriorSpec::name() of fusion.prior, for the record
  double alpha_min = 0.02;  //!< the search interval of α
  double alpha_max = 2.0;
};

//! The fit for one number of words k.
struct TemperedWords {
  int words = 0;                //!< k
  double alpha = 1;             //!< α_k, minimising the mean log-loss
  double log_loss = 0;          //!< mean cross-entropy −Σ_d p(d) log p_α(d | …) at α_k
  double log_loss_at_one = 0;   //!< the same at α = 1 (plain fusion)
  std::size_t images = 0;       //!< fit images with at least k usable words
  std::size_t samples = 0;      //!< images × draws scored
};

//! The fitted exponents α_1 … α_K with how and from what they were fitted.
struct FusionTempering {
  static constexpr std::string_view kFiletype = "hazsim-fusion-tempering";
  //! Version 2: the caches read as CacheSources (perception/cache_sources.hpp), and the images
  //! left out of the fit.
  static constexpr std::int64_t kVersion = 2;

  std::vector<TemperedWords> rows; //!< k = 1 … K, in order
  TemperingSettings settings;
  int folds = 0;                   //!< K-fold over the train+val scenes (the language cache's folds)
  std::size_t fit_images = 0;      //!< train+val images with y_V and at least one usable word
  std::size_t images_without_vision = 0; //!< train+val images left out: no y_V
  std::size_t images_without_words = 0;  //!< train+val images left out: no usable word
  CacheSources sources;            //!< the two caches it was fitted on (no tempering part)
  Provenance provenance;

  //! K: the largest number of words an exponent was fitted for.
  int max_words() const { return static_cast<int>(rows.size()); }
  //! α for `words` words: α_k for 1 ≤ k ≤ K; 1 for 0 words (nothing to temper). Throws UsageError
  //! for words > K (no exponent was fitted for so many; refit with a larger --max-words) and
  //! std::invalid_argument for words < 0.
  double alpha_for(int words) const;
  //! α_1 … α_K.
  std::vector<double> alphas() const;

  //! Why these exponents do not belong to fusion with the caches of these inputs keys and this
  //! floor (a cache's inputs key or the floor differs), or "" when they do.
  std::string mismatch(const std::string& vision_inputs_key, const std::string& language_inputs_key,
                       double likelihood_floor) const;

  //! Writes the file atomically.
  void save(const std::filesystem::path& path) const;
  //! Reads and checks a file (layout, k = 1 … K in order, α within the fitted interval, finite
  //! losses); InputError naming the file otherwise.
  static FusionTempering load(const std::filesystem::path& path);
};

//! Fills the tempering part of `sources`: these exponents, read from `file`.
void describe_tempering(CacheSources& sources, const FusionTempering& tempering, const std::filesystem::path& file);

//! Fuses y_V (when not 0) and `words` into `posterior` as missions and tables do, the words raised
//! to `alpha`: l_V(y_V | d) · Πₖ l_L(y_Lᵏ | d)^α. α = 1 is plain fusion, bit for bit.
void observe_tempered(DangerPosterior& posterior, const LikelihoodMatrix& vision_likelihood, int vision,
                      const LikelihoodMatrix& language_likelihood, std::span<const int> words, double alpha);

} // namespace hazsim
