#pragma once
//! \file language_likelihood.hpp
//! The language likelihood l_L(i | d) = p(y_L = i | D = d) (paper Eq. 12): K-fold cross-validation
//! over the scenes of the given tuples (train+val pooled), a word classifier fitted on the ratings
//! η of K − 1 folds predicting the held-out fold. "True" D is, by default, the ground-truth danger
//! D̃ of the word's image — fusion estimates an image's danger — or the annotator's rating η.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/language/language_data.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace hazsim {

//! What the likelihood's columns condition on.
enum class LikelihoodTruth { mode, rating };

//! "mode" or "rating" (the `truth` attribute of a stored likelihood).
inline const EnumText<LikelihoodTruth> kTruthWords{{LikelihoodTruth::mode, "mode"}, {LikelihoodTruth::rating, "rating"}};
inline std::string_view truth_name(LikelihoodTruth truth) { return kTruthWords.name(truth); }
inline std::optional<LikelihoodTruth> parse_truth(std::string_view name) { return kTruthWords.parse(name); }

struct LanguageLikelihoodSettings {
  std::string model = "SVM-rbf";
  int folds = 9;
  LikelihoodTruth truth = LikelihoodTruth::mode;
  ClassifierSettings classifier; //!< probabilities are never needed here and are not fitted
};

//! Cross-validates `settings.model` over `tuples` (indices into Dataset::keywords()).
CrossValidatedLikelihood language_likelihood(const Dataset& dataset, const KeywordFeatures& features,
                                             std::span<const std::size_t> tuples,
                                             const LanguageLikelihoodSettings& settings);

} // namespace hazsim
