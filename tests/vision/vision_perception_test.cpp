#include "hazsim/core/error.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/tables/vision_calibration.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include "synthetic_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

VisionRequest surrogate_request(std::uint64_t seed = 1, std::string like = "VGG-13",
                                SurrogateCalibration on = SurrogateCalibration::test) {
  VisionRequest request;
  request.like_row = table_one_row(like);
  request.like = std::move(like);
  request.seed = seed;
  request.folds = 3;
  request.calibrate_on = on;
  return request;
}

// The same images, with every test image's votes and D̃ replaced.
Dataset with_other_test_labels(const Dataset& dataset) {
  std::vector<Image> images = dataset.images();
  for (Image& image : images) {
    if (image.split == Split::test) {
      image.votes = {0, 0, 0, 0, 15};
      image.mode = 5;
    }
  }
  return Dataset::from_records(std::move(images), dataset.keywords(), dataset.source_sha256(), "synthetic");
}

TEST(VisionPerception, SurrogateCacheIsLabelledRebuiltOnlyWhenInputsChange) {
  TempDir dir;
  const Dataset dataset = testing::synthetic_dataset();
  const Derived<VisionCache> first = reuse_or_build_vision_cache(dataset, surrogate_request(), dir / "v.h5", false);
  EXPECT_TRUE(first.rebuilt);
  EXPECT_TRUE(first.content.is_surrogate());
  EXPECT_THAT(first.content.source_detail, HasSubstr("surrogate CNN (not a real network) like VGG-13"));
  EXPECT_EQ(vision_source_label(first.content), "surrogate CNN like VGG-13");
  const auto parameters = nlohmann::json::parse(first.content.source_parameters);
  EXPECT_EQ(parameters["like"], "VGG-13");
  EXPECT_EQ(parameters["seed"], 1);
  EXPECT_EQ(parameters["fit"]["splits"], "test"); // Table I is a test-set table
  EXPECT_THAT(first.content.source_detail, HasSubstr("calibrated to Table I's VGG-13 (47.5 / 1.24 / 79.2) on the"));
  EXPECT_EQ(first.content.likelihood.per_fold.size(), 3u);
  EXPECT_TRUE(std::all_of(first.content.prediction.begin(), first.content.prediction.end(),
                          [](std::int8_t y) { return is_danger_level(y); }));

  const Derived<VisionCache> again = reuse_or_build_vision_cache(dataset, surrogate_request(), dir / "v.h5", false);
  EXPECT_FALSE(again.rebuilt);
  EXPECT_EQ(again.content.prediction, first.content.prediction);
  EXPECT_TRUE(reuse_or_build_vision_cache(dataset, surrogate_request(), dir / "v.h5", true).rebuilt);

  const Derived<VisionCache> other_seed = reuse_or_build_vision_cache(dataset, surrogate_request(2), dir / "v.h5", false);
  EXPECT_TRUE(other_seed.rebuilt);
  EXPECT_NE(other_seed.content.confidence, first.content.confidence);
  EXPECT_TRUE(reuse_or_build_vision_cache(dataset, surrogate_request(2, "ResNet-101"), dir / "v.h5", false).rebuilt);
  EXPECT_TRUE(
      reuse_or_build_vision_cache(dataset, surrogate_request(2, "ResNet-101", SurrogateCalibration::train_and_val), dir / "v.h5", false)
          .rebuilt);
}

TEST(VisionPerception, TestCalibrationMatchesTheRowsExpectedTestMetrics) {
  // On the real test images the paper's chosen network, VGG-13, is matched within a point of
  // top-1 and off-by-1 and 0.02 of RMSE, in expectation over the surrogate's noise.
  const Dataset& dataset = testing::real_dataset();
  const VisionCalibrationRow row = calibrate_surrogate(dataset, "VGG-13", SurrogateCalibration::test, 1);
  EXPECT_NEAR(100 * row.expected_test.top1, 47.5, 1.0);
  EXPECT_NEAR(row.expected_test.rmse, 1.24, 0.02);
  EXPECT_NEAR(100 * row.expected_test.off_by_one, 79.2, 1.0);
  EXPECT_EQ(row.expected_test.count, 101u);
  // Matched on train+val instead, the surrogate is stronger than the paper's network on test.
  const VisionCalibrationRow elsewhere = calibrate_surrogate(dataset, "VGG-13", SurrogateCalibration::train_and_val, 1);
  EXPECT_GT(elsewhere.expected_test.top1, row.expected_test.top1 + 0.02);
  const std::string csv = vision_calibration_csv(std::vector<VisionCalibrationRow>{row, elsewhere});
  EXPECT_THAT(csv, ::testing::StartsWith("row,calibrated_on,top1_expected,rmse_expected,off1_expected,top1_test,rmse_test,"
                                       "off1_test,paper_top1,paper_rmse,paper_off1,sigma,lapse,temperature\nVGG-13,test,"));
  EXPECT_THAT(csv, HasSubstr("\nVGG-13,train+val,"));
}

TEST(VisionPerception, TrainAndValCalibrationNeverLooksAtTestLabels) {
  TempDir dir;
  const Dataset dataset = testing::synthetic_dataset();
  const Dataset relabelled = with_other_test_labels(dataset);
  const VisionRequest request = surrogate_request(1, "VGG-13", SurrogateCalibration::train_and_val);
  const VisionCache a = reuse_or_build_vision_cache(dataset, request, dir / "a.h5", false).content;
  const VisionCache b = reuse_or_build_vision_cache(relabelled, request, dir / "b.h5", false).content;
  const auto pa = nlohmann::json::parse(a.source_parameters), pb = nlohmann::json::parse(b.source_parameters);
  EXPECT_EQ(pa["noise_sd"], pb["noise_sd"]);
  EXPECT_EQ(pa["lapse_rate"], pb["lapse_rate"]);
  EXPECT_EQ(pa["temperature"], pb["temperature"]);
  EXPECT_EQ(a.likelihood.mean.row_major(), b.likelihood.mean.row_major());
  for (std::size_t i : images_of_split(dataset, Split::train)) {
    EXPECT_EQ(a.prediction[i], b.prediction[i]);
  }
}

TEST(VisionPerception, UnknownTableOneRowIsRefusedWithTheNames) {
  TempDir dir;
  try {
    reuse_or_build_vision_cache(testing::synthetic_dataset(), surrogate_request(1, "AlexNet"), dir / "v.h5", false);
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_THAT(error.what(), HasSubstr("'AlexNet' is not a row of the paper's Table I (VGG-11, VGG-13"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "v.h5"));
  // The paper's own spelling is accepted.
  EXPECT_NO_THROW(reuse_or_build_vision_cache(testing::synthetic_dataset(), surrogate_request(1, "vggnet-16"), dir / "v.h5", false));
}

TEST(VisionPerception, PartialImportIsCachedButRefusedByWhatNeedsTheMissingImages) {
  TempDir dir;
  const Dataset dataset = testing::synthetic_dataset();
  std::string csv = "img_path,class\n";
  for (const Image& image : dataset.images()) {
    if (image.split != Split::test) {
      csv += image.img_path + "," + std::to_string(image.mode) + "\n";
    }
  }
  testing::write_text(dir / "preds.csv", csv);
  VisionRequest request;
  request.source = VisionSourceKind::import;
  request.import_file = dir / "preds.csv";
  request.folds = 3;
  const VisionCache cache = reuse_or_build_vision_cache(dataset, request, dir / "v.h5", false).content;
  EXPECT_FALSE(cache.is_surrogate());
  EXPECT_EQ(vision_source_label(cache), "imported CNN outputs");
  EXPECT_THAT(cache.source_detail, HasSubstr("preds.csv (sha256 "));
  // A perfect CNN on train+val: the likelihood is the identity.
  for (int i = 1; i <= 5; ++i) {
    EXPECT_NEAR(cache.likelihood.mean(i, i), 1.0, 1e-15);
  }
  const std::vector<std::size_t> test = images_of_split(dataset, Split::test);
  EXPECT_EQ(images_without_prediction(cache, test).size(), test.size());
  try {
    require_vision_predictions(dataset, cache, test, "the fusion table");
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_THAT(error.what(), HasSubstr(fmt::format("the fusion table needs a vision prediction for each of its {} "
                                                    "images, but {} have none (first: {})",
                                                    test.size(), test.size(), dataset.images()[test[0]].img_path)));
  }
  const DangerMetrics on_train = vision_metrics(dataset, cache, images_of_split(dataset, Split::train));
  EXPECT_EQ(on_train.top1, 1.0);
  EXPECT_EQ(vision_metrics(dataset, cache, test).count, 0u);
}

TEST(VisionPerception, LikelihoodNeedsEnoughTrainAndValScenesWithPredictions) {
  const Dataset dataset = testing::synthetic_dataset();
  std::vector<std::int8_t> prediction(dataset.images().size(), 0);
  prediction[0] = 3; // one image of one scene
  try {
    vision_likelihood(dataset, prediction, 3);
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_THAT(error.what(), HasSubstr("only 1 train+val images in 1 scenes have a prediction"));
  }
}

TEST(VisionPerception, LikelihoodIgnoresTestImages) {
  const Dataset dataset = testing::synthetic_dataset();
  std::vector<std::int8_t> prediction(dataset.images().size(), 1);
  const StoredLikelihood before = vision_likelihood(dataset, prediction, 3);
  for (std::size_t i : images_of_split(dataset, Split::test)) {
    prediction[i] = 5;
  }
  EXPECT_EQ(vision_likelihood(dataset, prediction, 3).mean.row_major(), before.mean.row_major());
  EXPECT_EQ(before.truth, "mode");
}

} // namespace
} // namespace hazsim
