#pragma once
//! \file language_perception.hpp
//! Building the language perception cache (docs/data-formats.md, `hazsim-language-cache`): the
//! cross-validated likelihood l_L, the final word classifier, and its prediction and class
//! probabilities for every keyword tuple of the dataset. The cache records the key of everything
//! that determines it, so it is rebuilt exactly when an input or a parameter changes.

#include "hazsim/io/derived_file.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/language/language_data.hpp"
#include "hazsim/language/language_likelihood.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace hazsim {

//! libsvm's kernel cache per binary problem that `hazsim perceive` uses, in MB. Kernel values are
//! table look-ups (see svm_classifier.hpp), so recomputing a column is cheap; a large cache costs
//! more than it saves (libsvm's shrinking swaps indices in every cached column).
inline constexpr double kDefaultSvmCacheMb = 20;

//! Raised whenever the language code (features, classifiers, this module) changes what a cache or
//! Table II holds for the same inputs; both inputs keys include it.
//! 2: libsvm-order kernels, k-NN tie order, LR tolerance 1e-4.
inline constexpr int kLanguagePerceptionRevision = 2;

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

//! The SHA-256 of the word vectors' source recorded in the embedding store at `store_file`;
//! InputError when it is not a readable store (run `make setup` or `hazsim data embeddings`).
std::string embedding_source_sha256(const std::filesystem::path& store_file);

//! The tuple counts per split that a cache recorded when it was built (its build settings).
std::array<LanguageSplitCounts, kSplitCount> recorded_split_counts(const LanguageCache& cache);

//! The cache for these inputs and settings at `output` (io/derived_file.hpp): reused when the
//! file there records the same inputs key (and `force` is false), else built from the store (and
//! the build's times put in `times` when given) and saved atomically.
Derived<LanguageCache> reuse_or_build_language_cache(const Dataset& dataset, const std::filesystem::path& store_file,
                                                     const LanguagePerceptionSettings& settings,
                                                     const std::filesystem::path& output, bool force,
                                                     LanguageBuildTimes* times = nullptr);

//! The cache at `cache_file` with its fitted model, checked to be made from this dataset and the
//! store's word vectors (what asking the model about new words needs); UsageError when there is
//! no file, InputError when it holds no model or is stale.
LanguageCache load_current_language_cache(const std::filesystem::path& cache_file, const Dataset& dataset,
                                          const std::filesystem::path& store_file);

} // namespace hazsim
