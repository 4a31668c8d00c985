#include "hazsim/core/error.hpp"
#include "hazsim/language/language_data.hpp"
#include "hazsim/language/language_likelihood.hpp"
#include "hazsim/language/language_perception.hpp"
#include "hazsim/tables/language_table.hpp"

#include "language_test_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

using ::testing::ElementsAre;
using testing::SyntheticLanguageFiles;
using testing::TempDir;

TEST(LanguageData, TextFeaturesAreOneVectorAMeanOrNothing) {
  SyntheticLanguageFiles files;
  const TextFeature single = text_feature("d2w0", files.store);
  EXPECT_EQ(single.kind, KeywordKind::single_word);
  EXPECT_THAT(single.vector, ElementsAre(0, 3, 0, 0, 0, 0));
  const TextFeature multi = text_feature("d1w0 nothing d3w0", files.store);
  EXPECT_EQ(multi.kind, KeywordKind::multi_word);
  EXPECT_THAT(multi.vector, ElementsAre(1.5, 0, 1.5, 0, 0, 0)); // the words that have a vector
  EXPECT_EQ(text_feature("nothing at all", files.store).kind, KeywordKind::out_of_vocabulary);
  EXPECT_TRUE(text_feature("", files.store).vector.empty());
}

TEST(LanguageData, TrainingTuplesAreNormalisedSingleWordsWithAVector) {
  SyntheticLanguageFiles files;
  const KeywordFeatures features = keyword_features(files.dataset, files.store);
  const LanguageTuples tuples = language_tuples(files.dataset, features);
  // Per image 7 tuples: 4 single words, 1 multi-word, 1 unknown word, 1 untidy known word.
  const std::array<std::size_t, 3> images{8 * 4, 4 * 4, 3 * 4};
  for (std::size_t s = 0; s < 3; ++s) {
    const LanguageSplitCounts& c = tuples.counts[s];
    EXPECT_EQ(c.tuples, 7 * images[s]);
    EXPECT_EQ(c.single_word, 6 * images[s]);
    EXPECT_EQ(c.out_of_vocabulary, images[s]);
    EXPECT_EQ(c.used, 5 * images[s]);
    EXPECT_EQ(tuples.by_split[s].size(), c.used);
  }
  const auto& keywords = files.dataset.keywords();
  EXPECT_EQ(features.texts[features.text_of_tuple[6]], "d1w2"); // "  D1w2 "
  EXPECT_EQ(features.kind_of_tuple(4), KeywordKind::multi_word);
  EXPECT_EQ(features.kind_of_tuple(5), KeywordKind::out_of_vocabulary);
  for (std::size_t t : tuples.of({Split::train, Split::val, Split::test})) {
    EXPECT_EQ(features.kind_of_tuple(t), KeywordKind::single_word) << keywords[t].text;
  }
  const std::vector<std::size_t> first{2, 3}; // "d1w2" rated 1, then 2
  EXPECT_THAT(tuple_ratings(files.dataset, first), ElementsAre(1, 2));
  EXPECT_THAT(tuple_image_modes(files.dataset, first), ElementsAre(1, 1));
  EXPECT_EQ(tuple_features(features, first).row(1), tuple_features(features, first).row(0)); // same word
}

TEST(LanguageData, PredictTuplesAsksOncePerTextAndRefusesUnknownWords) {
  SyntheticLanguageFiles files;
  const KeywordFeatures features = keyword_features(files.dataset, files.store);
  const LanguageTuples tuples = language_tuples(files.dataset, features);
  const std::vector<std::size_t> train = tuples.of({Split::train});
  const auto model = make_classifier("SVM-rbf");
  model->fit(tuple_features(features, train), tuple_ratings(files.dataset, train));
  const std::vector<std::size_t> test = tuples.of({Split::test});
  const std::vector<int> predicted = predict_tuples(*model, features, test);
  // Each word's training ratings are mostly its level: the model says the level.
  EXPECT_EQ(predicted, tuple_image_modes(files.dataset, test));
  EXPECT_THROW(predict_tuples(*model, features, std::vector<std::size_t>{5}), std::invalid_argument);
}

TEST(LanguageLikelihood, FoldsKeepScenesWholeAndColumnsArePmfs) {
  SyntheticLanguageFiles files;
  const KeywordFeatures features = keyword_features(files.dataset, files.store);
  const LanguageTuples tuples = language_tuples(files.dataset, features);
  const std::vector<std::size_t> pooled = tuples.of({Split::train, Split::val});
  LanguageLikelihoodSettings settings;
  settings.model = "SVM-linear";
  settings.folds = 4;
  const CrossValidatedLikelihood likelihood = language_likelihood(files.dataset, features, pooled, settings);
  ASSERT_EQ(likelihood.per_fold.size(), 4u);
  EXPECT_TRUE(likelihood.mean.is_column_stochastic(1e-12));
  // Every fold's counts are the tuples of exactly its scenes.
  std::vector<std::size_t> tuples_in_fold(4, 0);
  for (std::size_t t : pooled) {
    const int fold = likelihood.folds.fold_of_scene[files.dataset.images()[files.dataset.keywords()[t].image].scene_index];
    ASSERT_GE(fold, 0);
    ++tuples_in_fold[static_cast<std::size_t>(fold)];
  }
  for (std::size_t f = 0; f < 4; ++f) {
    std::size_t counted = 0;
    for (const auto& row : likelihood.counts[f]) {
      counted += std::accumulate(row.begin(), row.end(), std::size_t{0});
    }
    EXPECT_EQ(counted, tuples_in_fold[f]);
  }
  // Words say their image's level, so the likelihood is near the identity.
  for (int d = 1; d <= kDangerLevels; ++d) {
    EXPECT_GT(likelihood.mean(d, d), 0.9);
  }
  settings.model = "no-such-model";
  EXPECT_THROW(language_likelihood(files.dataset, features, pooled, settings), UsageError);
  settings.model = "1-NN";
  settings.folds = 100;
  EXPECT_THROW(language_likelihood(files.dataset, features, pooled, settings), UsageError); // > scenes
}

TEST(LanguageLikelihood, RealDataNineFoldsOverTrainAndVal) {
  const Dataset& dataset = testing::real_dataset();
  const KeywordFeatures features = keyword_features(dataset, testing::real_embeddings());
  const LanguageTuples tuples = language_tuples(dataset, features);
  // The paper's 31K / 4K / 4K (issue: about 31.2K / 4.2K / 3.9K with GloVe 6B-100d).
  EXPECT_NEAR(static_cast<double>(tuples.counts[0].used), 31200, 300);
  EXPECT_NEAR(static_cast<double>(tuples.counts[1].used), 4200, 100);
  EXPECT_NEAR(static_cast<double>(tuples.counts[2].used), 3900, 100);
  const std::vector<std::size_t> pooled = tuples.of({Split::train, Split::val});
  LanguageLikelihoodSettings settings;
  settings.model = "1-NN"; // fast; the SVM's likelihood is what `hazsim perceive language` builds
  for (LikelihoodTruth truth : {LikelihoodTruth::mode, LikelihoodTruth::rating}) {
    settings.truth = truth;
    const CrossValidatedLikelihood likelihood = language_likelihood(dataset, features, pooled, settings);
    EXPECT_EQ(likelihood.per_fold.size(), 9u);
    EXPECT_TRUE(likelihood.mean.is_column_stochastic(1e-12));
    std::size_t total = 0;
    for (const auto& fold : likelihood.counts) {
      for (const auto& row : fold) {
        total += std::accumulate(row.begin(), row.end(), std::size_t{0});
      }
    }
    EXPECT_EQ(total, pooled.size());
  }
}

LanguagePerceptionSettings fast_settings() {
  LanguagePerceptionSettings settings;
  settings.folds = 3;
  return settings;
}

TEST(LanguageCache, BuildSaveLoadRoundTrip) {
  SyntheticLanguageFiles files;
  const LanguageCache built = build_language_cache(files.dataset, files.store, fast_settings(), "test-revision");
  built.save(files.directory / "language.h5");
  const LanguageCache loaded = LanguageCache::load(files.directory / "language.h5", files.dataset.keywords().size());
  EXPECT_EQ(loaded.kind, built.kind);
  EXPECT_EQ(loaded.prediction, built.prediction);
  EXPECT_EQ(loaded.probabilities, built.probabilities);
  EXPECT_EQ(loaded.text, built.text);
  EXPECT_EQ(loaded.cv_prediction, built.cv_prediction);
  EXPECT_EQ(loaded.cv_fold, built.cv_fold);
  EXPECT_EQ(loaded.model, "SVM-rbf");
  EXPECT_EQ(loaded.trained_on, "train");
  EXPECT_EQ(loaded.build_settings, built.build_settings);
  EXPECT_EQ(loaded.likelihood.truth, "mode");
  EXPECT_EQ(loaded.likelihood.per_fold.size(), 3u);
  EXPECT_EQ(loaded.provenance.inputs_key, built.provenance.inputs_key);
  EXPECT_EQ(loaded.provenance.git_revision, "test-revision");
  ASSERT_TRUE(loaded.classifier);
  EXPECT_TRUE(loaded.classifier->has_probabilities());

  const KeywordFeatures features = keyword_features(files.dataset, files.store);
  for (std::size_t t = 0; t < 7; ++t) { // one image's tuples: every kind
    SCOPED_TRACE(t);
    EXPECT_EQ(loaded.kind[t], features.kind_of_tuple(t));
    EXPECT_EQ(loaded.usable(t), features.kind_of_tuple(t) == KeywordKind::single_word);
    if (loaded.kind[t] == KeywordKind::out_of_vocabulary) {
      EXPECT_EQ(loaded.prediction[t], 0);
      continue;
    }
    const FeatureMatrix row = features.text_vectors.row(features.text_of_tuple[t]);
    EXPECT_EQ(loaded.classifier->predict(row)[0], loaded.prediction[t]);
    EXPECT_EQ(loaded.classifier->predict_probabilities(row)[0], loaded.probabilities[t]);
    EXPECT_EQ(loaded.text[t], features.texts[features.text_of_tuple[t]]);
  }
  EXPECT_EQ(loaded.prediction[0], 1); // "d1w0" in a level-1 image
}

TEST(LanguageCache, OutOfFoldPredictionsAreTheFoldModelsEstimatesBehindTheCounts) {
  SyntheticLanguageFiles files;
  const LanguageCache cache = build_language_cache(files.dataset, files.store, fast_settings(), "r");
  const KeywordFeatures features = keyword_features(files.dataset, files.store);
  const std::size_t folds = cache.likelihood.per_fold.size();
  std::vector<ConfusionCounts> counts(folds, ConfusionCounts{});
  std::vector<std::vector<std::size_t>> in_fold(folds);
  for (std::size_t t = 0; t < cache.kind.size(); ++t) {
    const KeywordTuple& tuple = files.dataset.keywords()[t];
    const Image& image = files.dataset.images()[tuple.image];
    const bool training_tuple = image.split != Split::test && cache.kind[t] == KeywordKind::single_word;
    ASSERT_EQ(cache.cv_prediction[t] != 0, training_tuple) << t;
    ASSERT_EQ(cache.cv_fold[t] >= 0, training_tuple) << t;
    if (training_tuple) {
      const auto fold = static_cast<std::size_t>(cache.cv_fold[t]);
      ++counts[fold][static_cast<std::size_t>(cache.cv_prediction[t] - 1)][static_cast<std::size_t>(image.mode - 1)];
      in_fold[fold].push_back(t);
    }
  }
  EXPECT_EQ(counts, cache.likelihood.counts); // the likelihood is made of exactly these estimates
  // Fold 1's estimates are those of a model fitted on the other folds' tuples.
  std::vector<std::size_t> training;
  for (std::size_t f = 0; f < folds; ++f) {
    if (f != 1) {
      training.insert(training.end(), in_fold[f].begin(), in_fold[f].end());
    }
  }
  std::sort(training.begin(), training.end());
  const auto model = make_classifier("SVM-rbf");
  model->fit(tuple_features(features, training), tuple_ratings(files.dataset, training));
  const std::vector<int> refitted = predict_tuples(*model, features, in_fold[1]);
  for (std::size_t j = 0; j < in_fold[1].size(); ++j) {
    EXPECT_EQ(refitted[j], cache.cv_prediction[in_fold[1][j]]);
  }
}

TEST(LanguageCache, SameOnAnyNumberOfThreads) {
#ifdef _OPENMP
  SyntheticLanguageFiles files;
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const LanguageCache one = build_language_cache(files.dataset, files.store, fast_settings(), "r");
  omp_set_num_threads(std::max(threads, 3));
  const LanguageCache many = build_language_cache(files.dataset, files.store, fast_settings(), "r");
  omp_set_num_threads(threads);
  EXPECT_EQ(one.prediction, many.prediction);
  EXPECT_EQ(one.probabilities, many.probabilities);
  EXPECT_EQ(one.likelihood.mean.row_major(), many.likelihood.mean.row_major());
  EXPECT_EQ(one.likelihood.counts, many.likelihood.counts);
  EXPECT_EQ(one.cv_prediction, many.cv_prediction);
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(LanguageCache, InputsKeyChangesWithEveryInputAndParameter) {
  const LanguagePerceptionSettings base = fast_settings();
  const std::string key = language_inputs_key("data", "vectors", base);
  EXPECT_EQ(language_inputs_key("data", "vectors", base), key);
  EXPECT_NE(language_inputs_key("other", "vectors", base), key);
  EXPECT_NE(language_inputs_key("data", "other", base), key);
  std::vector<LanguagePerceptionSettings> changed(5, base);
  changed[0].model = "LR";
  changed[1].folds = 9;
  changed[2].truth = LikelihoodTruth::rating;
  changed[3].train_on_validation = true;
  changed[4].seed = 2;
  std::set<std::string> keys{key};
  for (const auto& settings : changed) {
    keys.insert(language_inputs_key("data", "vectors", settings));
  }
  EXPECT_EQ(keys.size(), 6u);
  LanguagePerceptionSettings faster = base;
  faster.svm_cache_mb = 500; // speed only: the same content
  EXPECT_EQ(language_inputs_key("data", "vectors", faster), key);
}

TEST(LanguageCache, StaleOrMissingCachesAreDetected) {
  SyntheticLanguageFiles files;
  const auto path = files.directory / "language.h5";
  EXPECT_FALSE(recorded_inputs_key(path, {LanguageCache::kFiletype, LanguageCache::kVersion}));
  testing::write_text(path, "not HDF5");
  EXPECT_FALSE(recorded_inputs_key(path, {LanguageCache::kFiletype, LanguageCache::kVersion}));
  LanguagePerceptionSettings settings = fast_settings();
  settings.model = "5-NN";
  const LanguageCache cache = build_language_cache(files.dataset, files.store, settings, "r");
  cache.save(path);
  const std::string current = language_inputs_key(files.dataset.source_sha256(), files.store.source().sha256, settings);
  EXPECT_EQ(recorded_inputs_key(path, {LanguageCache::kFiletype, LanguageCache::kVersion}), current);
  settings.folds = 4;
  EXPECT_NE(recorded_inputs_key(path, {LanguageCache::kFiletype, LanguageCache::kVersion}),
            language_inputs_key(files.dataset.source_sha256(), files.store.source().sha256, settings));
  EXPECT_THROW(LanguageCache::load(path, files.dataset.keywords().size() + 1), InputError); // another dataset
}

TEST(LanguageTable, RowsCsvAndPaperNumbers) {
  SyntheticLanguageFiles files;
  const KeywordFeatures features = keyword_features(files.dataset, files.store);
  const LanguageTuples tuples = language_tuples(files.dataset, features);
  const auto rows = measure_language_table(files.dataset, features, tuples, table_model_names(), {});
  ASSERT_EQ(rows.size(), 8u);
  for (const LanguageTableRow& row : rows) {
    EXPECT_EQ(row.metrics.count, tuples.counts[2].used);
  }
  EXPECT_EQ(rows[7].model, "SVM-rbf");
  // Test tuples are rated with their image's level 4 times in 5 (once a neighbour): top-1 = 80 %.
  EXPECT_NEAR(rows[7].metrics.top1, 0.8, 1e-12);
  const std::string csv = language_table_csv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "model,top1,rmse,off_by_1,paper_top1,paper_rmse,paper_off_by_1,solver");
  EXPECT_EQ(testing::line_count(csv), 9);
  EXPECT_THAT(csv, ::testing::HasSubstr(fmt::format("\nSVM-rbf,80,{},100,37.6,1.63,68.5,", rows[7].metrics.rmse)));
  EXPECT_THAT(language_table_markdown(rows), ::testing::HasSubstr("| SVM-rbf | 80.0 | 0.45 | 100.0 | 37.6 | 1.63 | 68.5 |"));
  EXPECT_EQ(paper_table_two().size(), 9u);
  EXPECT_EQ(paper_table_two()[4].name, "LR");
  EXPECT_THROW(measure_language_table(files.dataset, features, tuples, std::vector<std::string>{"LDA"}, {}), UsageError);
}

} // namespace
} // namespace hazsim
