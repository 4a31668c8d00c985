#pragma once
//! \file language_perception.hpp
//! Building the language perception cache (docs/data-formats.md, `hazsim-language-cache`): the
//! cross-validated likelihood l_L, the final word classifier, and its prediction and class
//! probabilities for every keyword tuple of the dataset. The cache records the key of everything
//! that determines it, so it is rebuilt exactly when an input or a parameter changes.

#include "hazsim/language/language_cache.hpp"
#include "hazsim/language/language_likelihood.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace hazsim {

//! libsvm's kernel cache per binary problem that `hazsim perceive` uses, in MB. Kernel values are
//! table look-ups (see svm_classifier.hpp), so recomputing a column is cheap; a large cache costs
//! more than it saves (libsvm's shrinking swaps indices in every cached column).
inline constexpr double kDefaultSvmCacheMb = 20;

struct LanguagePerceptionSettings {
  std::string model = "SVM-rbf";                 //!< the final model and the likelihood's
  int folds = 9;                                 //!< K of the likelihood
  LikelihoodTruth truth = LikelihoodTruth::mode; //!< what the likelihood's columns condition on
  bool train_on_validation = false;              //!< final model on train+val instead of train
  std::uint64_t seed = 1;                        //!< seeds libsvm's probability calibration
  double svm_cache_mb = kDefaultSvmCacheMb;      //!< speed only: not part of the inputs key

  //! "train" or "train+val".
  std::string trained_on() const { return train_on_validation ? "train+val" : "train"; }
};

//! The inputs key of a cache built from these inputs with these settings (see provenance.hpp).
std::string language_inputs_key(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                const LanguagePerceptionSettings& settings);

//! Wall times of a build, in seconds.
struct LanguageBuildTimes {
  double likelihood = 0;  //!< the K folds
  double final_model = 0; //!< fitting the final model (with probabilities)
  double total = 0;
};

//! Builds the cache. `git_revision` is recorded in its provenance.
LanguageCache build_language_cache(const Dataset& dataset, const EmbeddingStore& store,
                                   const LanguagePerceptionSettings& settings, const std::string& git_revision,
                                   LanguageBuildTimes* times = nullptr);

//! The inputs key recorded in the language cache at `path`, or nothing when there is no readable
//! cache of this layout there.
std::optional<std::string> recorded_language_inputs_key(const std::filesystem::path& path);

} // namespace hazsim
