#pragma once
//! \file language_cache.hpp
//! The language perception cache (`hazsim-language-cache`): the word classifier's prediction for
//! every keyword tuple of the dataset, the cross-validated language likelihood l_L, and for the
//! train+val tuples of that cross-validation the out-of-fold prediction (the estimate of the fold
//! model that did not see the tuple), which whatever else is fitted on train+val must use. The
//! simulator reads nothing of language perception but this file.

#include "hazsim/language/classifier.hpp"
#include "hazsim/core/danger.hpp"
#include "hazsim/perception/cache_sources.hpp"
#include "hazsim/perception/likelihood_io.hpp"
#include "hazsim/io/provenance.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace hazsim {

//! How a keyword tuple's text maps to a feature vector.
enum class KeywordKind : std::uint8_t {
  single_word = 0,       //!< one word with a GloVe vector: what the paper's human says
  multi_word = 1,        //!< the mean vector of its words that have one
  out_of_vocabulary = 2, //!< no word has a vector: no prediction
};

struct LanguageCache {
  static constexpr std::string_view kFiletype = "hazsim-language-cache";
  //! 2: the out-of-fold predictions `cv_prediction` and `cv_fold` were added.
  static constexpr std::int64_t kVersion = 2;

  // Per keyword tuple, in the order of Dataset::keywords().
  std::vector<KeywordKind> kind;
  std::vector<std::int8_t> prediction; //!< y_L in 1..5; 0 when out of vocabulary
  std::vector<DangerPmf> probabilities; //!< class probabilities; all zero when out of vocabulary
  std::vector<std::string> text;        //!< the normalised keyword (trimmed, lower-cased); may be
                                        //!< empty in files written before it was stored
  //! y_L of the likelihood's fold model that held the tuple out, in 1..5, for the train+val tuples
  //! of the cross-validation (single words with a vector); 0 for test tuples and tuples without a
  //! feature or outside the cross-validation.
  std::vector<std::int8_t> cv_prediction;
  //! The fold (0..K−1) that held the tuple out, −1 where cv_prediction is 0. Its fold's matrix is
  //! likelihood.per_fold[cv_fold].
  std::vector<std::int32_t> cv_fold;

  StoredLikelihood likelihood; //!< l_L(i | d)

  std::string model;            //!< e.g. "SVM-rbf"
  std::string model_parameters; //!< JSON object of the model's parameters
  std::string trained_on;       //!< which tuples trained the final model: "train" or "train+val"
  //! The fitted final model that made `prediction` (what `hazsim perceive word` asks); null when
  //! the file holds none.
  std::shared_ptr<const Classifier> classifier;
  //! JSON object: how the cache was built (model, folds, truth, seed, …) and the tuple counts.
  std::string build_settings;
  Provenance provenance;

  //! True for keywords a simulated human may say: single words with a prediction.
  bool usable(std::size_t keyword) const { return kind[keyword] == KeywordKind::single_word; }

  //! Writes the cache atomically; every per-tuple vector must have kind.size() entries (except
  //! `text`, which may be empty) — std::logic_error otherwise.
  void save(const std::filesystem::path& path) const;
  //! Reads and checks a cache; `keyword_count` is the dataset's number of tuples (checked).
  static LanguageCache load(const std::filesystem::path& path, std::size_t keyword_count);
};

//! Fills the language half of `sources`: the cache read from `file`.
void describe_language_cache(CacheSources& sources, const LanguageCache& cache, const std::filesystem::path& file);

} // namespace hazsim
