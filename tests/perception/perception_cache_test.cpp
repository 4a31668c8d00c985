#include "hazsim/core/error.hpp"
#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

StoredLikelihood small_likelihood() {
  const std::vector<std::uint32_t> scenes{0, 0, 1, 1};
  const std::vector<int> truth{1, 2, 1, 2};
  const std::vector<int> predicted{1, 2, 2, 2};
  return stored_likelihood(cross_validate_fixed_predictions(scenes, 2, truth, predicted, 2), "mode");
}

TEST(LanguageCache, RoundTrips) {
  TempDir dir;
  LanguageCache cache;
  cache.kind = {KeywordKind::single_word, KeywordKind::out_of_vocabulary, KeywordKind::multi_word};
  cache.prediction = {5, 0, 2};
  cache.probabilities = {DangerPmf{0, 0, 0, 0.25, 0.75}, DangerPmf{}, DangerPmf{0.1, 0.6, 0.1, 0.1, 0.1}};
  cache.cv_prediction = {4, 0, 0};
  cache.cv_fold = {1, -1, -1};
  cache.likelihood = small_likelihood();
  cache.model = "SVM-rbf";
  cache.model_parameters = R"({"C":1})";
  cache.trained_on = "train";
  cache.provenance = Provenance{"a", "b", "c", "d"};
  cache.save(dir / "l.h5");
  const LanguageCache loaded = LanguageCache::load(dir / "l.h5", 3);
  EXPECT_EQ(loaded.kind, cache.kind);
  EXPECT_EQ(loaded.prediction, cache.prediction);
  EXPECT_EQ(loaded.probabilities[0], cache.probabilities[0]);
  EXPECT_EQ(loaded.cv_prediction, cache.cv_prediction);
  EXPECT_EQ(loaded.cv_fold, cache.cv_fold);
  EXPECT_EQ(loaded.likelihood.mean.row_major(), cache.likelihood.mean.row_major());
  EXPECT_EQ(loaded.likelihood.per_fold.size(), 2u);
  EXPECT_EQ(loaded.likelihood.counts, cache.likelihood.counts);
  EXPECT_EQ(loaded.likelihood.truth, "mode");
  EXPECT_EQ(loaded.provenance.inputs_key, "d");
  EXPECT_TRUE(loaded.usable(0));
  EXPECT_FALSE(loaded.usable(1));
  EXPECT_FALSE(loaded.usable(2));
  EXPECT_THROW(LanguageCache::load(dir / "l.h5", 4), InputError); // another dataset
}

TEST(LanguageCache, RefusesAPredictionForAnUnknownWord) {
  TempDir dir;
  LanguageCache cache;
  cache.kind = {KeywordKind::out_of_vocabulary};
  cache.prediction = {3};
  cache.probabilities = {DangerPmf{0, 0, 1, 0, 0}};
  cache.cv_prediction = {0};
  cache.cv_fold = {-1};
  cache.likelihood = small_likelihood();
  cache.save(dir / "l.h5");
  EXPECT_THROW(LanguageCache::load(dir / "l.h5", 1), InputError);
}

TEST(LanguageCache, RefusesOutOfFoldPredictionsThatDoNotFit) {
  TempDir dir;
  auto cache_with = [](std::vector<std::int8_t> cv, std::vector<std::int32_t> folds) {
    LanguageCache cache;
    cache.kind = {KeywordKind::single_word, KeywordKind::multi_word};
    cache.prediction = {2, 3};
    cache.probabilities = {DangerPmf{0, 1, 0, 0, 0}, DangerPmf{0, 0, 1, 0, 0}};
    cache.cv_prediction = std::move(cv);
    cache.cv_fold = std::move(folds);
    cache.likelihood = small_likelihood(); // two folds
    return cache;
  };
  cache_with({2, 0}, {1, -1}).save(dir / "good.h5");
  EXPECT_EQ(LanguageCache::load(dir / "good.h5", 2).cv_fold[0], 1);
  cache_with({2, 0}, {2, -1}).save(dir / "fold.h5"); // only folds 0 and 1 exist
  EXPECT_THROW(LanguageCache::load(dir / "fold.h5", 2), InputError);
  cache_with({2, 0}, {-1, -1}).save(dir / "unfolded.h5");
  EXPECT_THROW(LanguageCache::load(dir / "unfolded.h5", 2), InputError);
  cache_with({2, 3}, {0, 0}).save(dir / "multi.h5"); // a multi-word keyword is not a training tuple
  EXPECT_THROW(LanguageCache::load(dir / "multi.h5", 2), InputError);
  cache_with({7, 0}, {0, -1}).save(dir / "level.h5");
  EXPECT_THROW(LanguageCache::load(dir / "level.h5", 2), InputError);
  EXPECT_THROW(cache_with({2}, {0}).save(dir / "short.h5"), std::logic_error);
}

TEST(VisionCache, RoundTripsAndChecksPmfs) {
  TempDir dir;
  VisionCache cache;
  cache.prediction = {4, 0};
  cache.confidence = {DangerPmf{0.1, 0.1, 0.1, 0.6, 0.1}, DangerPmf{}};
  cache.likelihood = small_likelihood();
  cache.source = "surrogate";
  cache.source_detail = "like VGG-13";
  cache.source_parameters = R"({"like":"VGG-13"})";
  cache.save(dir / "v.h5");
  const VisionCache loaded = VisionCache::load(dir / "v.h5", 2);
  EXPECT_TRUE(loaded.is_surrogate());
  EXPECT_EQ(loaded.source_parameters, cache.source_parameters);
  EXPECT_TRUE(loaded.has_prediction(0));
  EXPECT_FALSE(loaded.has_prediction(1));
  EXPECT_EQ(loaded.confidence[0], cache.confidence[0]);

  cache.confidence[0] = DangerPmf{0.5, 0.1, 0.1, 0.6, 0.1}; // sums to 1.4
  cache.save(dir / "bad.h5");
  try {
    VisionCache::load(dir / "bad.h5", 2);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("bad.h5: /images/confidence: row 0: does not sum to 1"));
  }
}


// Every PMF read from a cache is checked: finite, non-negative, summing to 1 within 1e-9 where
// there is a prediction, all zero where there is none; each fold's likelihood column likewise.
std::string vision_load_error(const VisionCache& cache) {
  TempDir dir;
  cache.save(dir / "bad.h5");
  try {
    VisionCache::load(dir / "bad.h5", cache.prediction.size());
  } catch (const InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "the cache loaded";
  return "";
}

VisionCache two_image_vision_cache() {
  VisionCache cache;
  cache.prediction = {4, 0};
  cache.confidence = {DangerPmf{0.1, 0.1, 0.1, 0.6, 0.1}, DangerPmf{}};
  cache.likelihood = small_likelihood();
  cache.source = "surrogate";
  cache.source_detail = "test";
  return cache;
}

TEST(VisionCache, RefusesPmfsThatAreNotPmfs) {
  VisionCache cache = two_image_vision_cache();
  cache.confidence[0] = DangerPmf{0.1, 0.1, 0.1, 0.6, 0.1 + 1e-7};
  EXPECT_THAT(vision_load_error(cache), HasSubstr("/images/confidence: row 0: does not sum to 1 within 1e-9"));
  cache = two_image_vision_cache();
  cache.confidence[0] = DangerPmf{0.1, 0.1, -0.1, 0.8, 0.1};
  EXPECT_THAT(vision_load_error(cache), HasSubstr("row 0: negative or non-finite value"));
  cache = two_image_vision_cache();
  cache.confidence[0][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(vision_load_error(cache), HasSubstr("row 0: negative or non-finite value"));
  cache = two_image_vision_cache();
  cache.confidence[1] = DangerPmf{0, 1, 0, 0, 0};
  EXPECT_THAT(vision_load_error(cache), HasSubstr("row 1: has no prediction (level 0) but non-zero values"));
  cache = two_image_vision_cache();
  cache.prediction[1] = 6;
  EXPECT_THAT(vision_load_error(cache), HasSubstr("/images/prediction: row 1: level 6 outside 0..5"));
}

TEST(VisionCache, RefusesAFoldLikelihoodThatIsNotColumnStochastic) {
  VisionCache cache = two_image_vision_cache();
  auto matrix = LikelihoodMatrix::uniform();
  cache.likelihood.per_fold = {matrix, matrix};
  cache.likelihood.counts = {ConfusionCounts{}, ConfusionCounts{}};
  {
    TempDir dir;
    cache.save(dir / "good.h5");
    EXPECT_NO_THROW(VisionCache::load(dir / "good.h5", 2));
  }
  matrix.at(2, 3) = 0.5; // column 3 now sums to 1.3
  cache.likelihood.per_fold[1] = matrix;
  EXPECT_THAT(vision_load_error(cache), HasSubstr("/likelihood/per_fold: fold 1: a column is neither a PMF"));
  cache.likelihood.mean = matrix;
  EXPECT_THAT(vision_load_error(cache), HasSubstr("/likelihood/mean: is not a likelihood"));
}

} // namespace
} // namespace hazsim
