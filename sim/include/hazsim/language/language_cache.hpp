#pragma once
//! \file language_cache.hpp
//! The language perception cache (`hazsim-language-cache`): the word classifier's prediction for
//! every keyword tuple of the dataset and the cross-validated language likelihood l_L. The
//! simulator reads nothing of language perception but this file.

#include "hazsim/language/classifier.hpp"
#include "hazsim/core/danger.hpp"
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
  static constexpr std::int64_t kVersion = 1;

  // Per keyword tuple, in the order of Dataset::keywords().
  std::vector<KeywordKind> kind;
  std::vector<std::int8_t> prediction; //!< y_L in 1..5; 0 when out of vocabulary
  std::vector<DangerPmf> probabilities; //!< class probabilities; all zero when out of vocabulary
  std::vector<std::string> text;        //!< the normalised keyword (trimmed, lower-cased); may be
                                        //!< empty in files written before it was stored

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

  void save(const std::filesystem::path& path) const;
  //! Reads and checks a cache; `keyword_count` is the dataset's number of tuples (checked).
  static LanguageCache load(const std::filesystem::path& path, std::size_t keyword_count);
};

} // namespace hazsim
