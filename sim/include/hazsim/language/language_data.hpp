#pragma once
//! \file language_data.hpp
//! The data of language perception (paper Section VI-B): every keyword tuple of the dataset as a
//! GloVe feature vector, and the training tuples (W, η) — single-word keywords (normalised: trimmed,
//! lower-cased) whose word has a vector, with the annotator's rating η, in the dataset's splits.

#include "hazsim/language/classifier.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/language/language_cache.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! A keyword text's feature: one word's vector, the mean vector of the words of a multi-word
//! keyword that have one, or nothing.
struct TextFeature {
  KeywordKind kind = KeywordKind::out_of_vocabulary;
  std::vector<double> vector; //!< empty when out of vocabulary
};

//! The feature of a normalised keyword text (see normalize_keyword).
TextFeature text_feature(std::string_view normalized, const EmbeddingStore& store);

//! The dataset's keyword tuples as features. Tuples with the same normalised text share one row.
struct KeywordFeatures {
  int dimensions = 0;
  std::vector<std::string> texts;            //!< distinct normalised texts, in order of first appearance
  std::vector<KeywordKind> text_kind;        //!< per distinct text
  FeatureMatrix text_vectors;                //!< per distinct text; zeros when out of vocabulary
  std::vector<std::uint32_t> text_of_tuple;  //!< per keyword tuple of the dataset

  KeywordKind kind_of_tuple(std::size_t tuple) const { return text_kind[text_of_tuple[tuple]]; }
};

KeywordFeatures keyword_features(const Dataset& dataset, const EmbeddingStore& store);

//! How the keyword tuples of one split become training tuples.
struct LanguageSplitCounts {
  std::size_t tuples = 0;            //!< every keyword tuple of the split
  std::size_t single_word = 0;       //!< of which one word after normalisation
  std::size_t out_of_vocabulary = 0; //!< single words without a GloVe vector: dropped
  std::size_t used = 0;              //!< single_word − out_of_vocabulary
};

//! The training tuples (W, η) per split: indices into Dataset::keywords().
struct LanguageTuples {
  std::array<std::vector<std::size_t>, kSplitCount> by_split;
  std::array<LanguageSplitCounts, kSplitCount> counts;

  //! The tuples of several splits, in dataset order.
  std::vector<std::size_t> of(std::initializer_list<Split> splits) const;
};

LanguageTuples language_tuples(const Dataset& dataset, const KeywordFeatures& features);

//! The feature rows of the given tuples (one per tuple, repeats included: what a model fits on).
FeatureMatrix tuple_features(const KeywordFeatures& features, std::span<const std::size_t> tuples);
//! The annotators' ratings η of the given tuples.
std::vector<int> tuple_ratings(const Dataset& dataset, std::span<const std::size_t> tuples);
//! The ground-truth danger D̃ (mode) of each tuple's image.
std::vector<int> tuple_image_modes(const Dataset& dataset, std::span<const std::size_t> tuples);

//! A fitted model's level for each tuple, predicting each distinct text once (deterministic models
//! give one answer per text). Every tuple must have a feature (not out of vocabulary).
std::vector<int> predict_tuples(const Classifier& model, const KeywordFeatures& features,
                                std::span<const std::size_t> tuples);

} // namespace hazsim
