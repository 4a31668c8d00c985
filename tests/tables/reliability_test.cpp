// The reliability of ŝ (tables/reliability.hpp) and its reports.

#include "hazsim/core/error.hpp"
#include "hazsim/tables/reliability.hpp"
#include "hazsim/tables/reliability_report.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include "synthetic_data.hpp"
#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

using ::testing::HasSubstr;

LikelihoodMatrix diagonal(double on_diagonal) { return testing::diagonal_likelihood(on_diagonal).mean; }

const ReliabilityRow& row(const ReliabilityTable& table, std::string_view modality, int tau) {
  for (const ReliabilityRow& candidate : table.rows) {
    if (candidate.modality == modality && candidate.tau == tau) {
      return candidate;
    }
  }
  throw std::logic_error("no such row");
}

ReliabilityInputs inputs_with(std::vector<ReliabilityImage> images) {
  ReliabilityInputs inputs;
  inputs.vision_likelihood = diagonal(0.5);
  inputs.language_likelihood = diagonal(0.4);
  inputs.images = std::move(images);
  return inputs;
}

ReliabilitySettings settings(int draws, std::vector<int> words = {1, 2}) {
  ReliabilitySettings s;
  s.draws = draws;
  s.words = std::move(words);
  return s;
}

TEST(Reliability, TheUniformPriorByHand) {
  // A certainly safe image (every vote 1): o = 1 at every τ. No sensor believes ŝ = τ/5, so the
  // Brier score is (1 − τ/5)² and the calibration error 1 − τ/5; a certainly deadly image (votes
  // all 5): o = 0 for τ ≤ 4, Brier (τ/5)².
  const ReliabilityInputs safe = inputs_with({{0, DangerPmf{1, 0, 0, 0, 0}, 1, {1, 1, 2}}});
  const ReliabilityTable table = compute_reliability(safe, settings(7));
  double pooled = 0;
  for (int tau = 1; tau <= 4; ++tau) {
    const ReliabilityRow& r = row(table, "no-sensor", tau);
    EXPECT_EQ(r.calibration.count, 7u);
    EXPECT_NEAR(r.calibration.brier, (1 - tau / 5.0) * (1 - tau / 5.0), 1e-12);
    EXPECT_NEAR(r.calibration.ece, 1 - tau / 5.0, 1e-12);
    EXPECT_EQ(r.calibration.mean_outcome, 1.0);
    EXPECT_EQ(r.mean_true, 1.0);
    pooled += (1 - tau / 5.0) * (1 - tau / 5.0) / 4;
  }
  EXPECT_EQ(row(table, "no-sensor", 0).calibration.count, 28u);
  EXPECT_NEAR(row(table, "no-sensor", 0).calibration.brier, pooled, 1e-12);
  const ReliabilityTable deadly = compute_reliability(inputs_with({{0, DangerPmf{0, 0, 0, 0, 1}, 5, {5}}}), settings(3));
  EXPECT_NEAR(row(deadly, "no-sensor", 2).calibration.brier, 0.16, 1e-12);
  EXPECT_EQ(row(deadly, "vision", 3).calibration.mean_outcome, 0.0);
  EXPECT_EQ(row(deadly, "vision", 3).mean_true, 0.0);
  // Vision alone for y_V = 1 (l_V diagonal ½): b = (.5, .125, .125, .125, .125), ŝ(τ = 1) = ½.
  EXPECT_NEAR(row(table, "vision", 1).calibration.mean_estimate, 0.5, 1e-12);
  EXPECT_NEAR(row(table, "vision", 1).calibration.brier, 0.25, 1e-12);
}

TEST(Reliability, OutcomesFollowTheTruePmfAndArePairedAcrossModalities) {
  // p = (½, ½, 0, 0, 0): survived at τ = 1 about half of the time, always at τ ≥ 2.
  const ReliabilityInputs inputs = inputs_with({{3, DangerPmf{0.5, 0.5, 0, 0, 0}, 2, {1, 2, 2, 3}},
                                                {8, DangerPmf{0.5, 0.5, 0, 0, 0}, 1, {2}}});
  const ReliabilityTable table = compute_reliability(inputs, settings(2000, {1, 3}));
  EXPECT_NEAR(row(table, "vision", 1).calibration.mean_outcome, 0.5, 0.03);
  EXPECT_EQ(row(table, "vision", 2).calibration.mean_outcome, 1.0);
  EXPECT_EQ(row(table, "vision", 1).mean_true, 0.5);
  for (const char* modality : {"no-sensor", "L-1", "VL-1", "VL-3"}) {
    EXPECT_EQ(row(table, modality, 1).calibration.mean_outcome, row(table, "vision", 1).calibration.mean_outcome);
  }
  EXPECT_EQ(table.images_short_of_words, 1u);
  EXPECT_TRUE(table.untempered_words.empty());
  EXPECT_THROW(row(table, "VLt-1", 1), std::logic_error); // no exponents, no VLt rows
}

TEST(Reliability, TemperedRowsWithExponentOneAreTheVlRowsAndTheResultIsThreadFree) {
  std::vector<ReliabilityImage> images;
  for (std::size_t i = 0; i < 30; ++i) {
    DangerPmf truth{};
    truth[i % 5] = 0.6;
    truth[(i + 1) % 5] = 0.4;
    std::vector<int> words;
    for (std::size_t w = 0; w < 2 + i % 6; ++w) {
      words.push_back(1 + static_cast<int>((i + 3 * w) % 5));
    }
    images.push_back({i, truth, 1 + static_cast<int>((i * 2) % 5), words});
  }
  const ReliabilityInputs inputs = inputs_with(images);
  ReliabilitySettings ones = settings(40, {1, 2, 5, 9});
  ones.tempered_alpha.assign(5, 1.0); // no exponent for k = 9
  const ReliabilityTable table = compute_reliability(inputs, ones);
  EXPECT_EQ(table.untempered_words, std::vector<int>{9});
  for (int k : {1, 2, 5}) {
    for (int tau : {1, 2, 3, 4, 0}) {
      const auto& vl = row(table, fmt::format("VL-{}", k), tau).calibration;
      const auto& vlt = row(table, fmt::format("VLt-{}", k), tau).calibration;
      EXPECT_EQ(vl.brier, vlt.brier);
      EXPECT_EQ(vl.ece, vlt.ece);
      EXPECT_EQ(vl.mean_estimate, vlt.mean_estimate);
    }
  }
  // Rows: 3 + 4 VL + 3 VLt modalities, each 4 τ + pooled.
  EXPECT_EQ(table.rows.size(), 10u * 5u);
#ifdef _OPENMP
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ReliabilityTable serial = compute_reliability(inputs, ones);
  omp_set_num_threads(std::max(3, threads));
  const ReliabilityTable parallel = compute_reliability(inputs, ones);
  omp_set_num_threads(threads);
  for (std::size_t r = 0; r < serial.rows.size(); ++r) {
    EXPECT_EQ(serial.rows[r].calibration.brier, parallel.rows[r].calibration.brier);
    EXPECT_EQ(serial.rows[r].calibration.ece, parallel.rows[r].calibration.ece);
  }
#endif
  // An exponent below 1 flattens the belief toward the prior's side of the vision estimate.
  ReliabilitySettings weak = ones;
  weak.tempered_alpha.assign(5, 0.3);
  const ReliabilityTable tempered = compute_reliability(inputs, weak);
  EXPECT_NE(row(tempered, "VLt-5", 0).calibration.brier, row(tempered, "VL-5", 0).calibration.brier);
  EXPECT_EQ(row(tempered, "VLt-5", 0).alpha, 0.3);
}

TEST(Reliability, RefusesBadSettings) {
  const ReliabilityInputs inputs = inputs_with({{0, DangerPmf{1, 0, 0, 0, 0}, 1, {1}}});
  EXPECT_THROW(compute_reliability(inputs, settings(0)), std::invalid_argument);
  EXPECT_THROW(compute_reliability(inputs, settings(2, {})), std::invalid_argument);
  EXPECT_THROW(compute_reliability(inputs, settings(2, {0})), std::invalid_argument);
  ReliabilitySettings taus = settings(2);
  taus.taus = {6};
  EXPECT_THROW(compute_reliability(inputs, taus), std::invalid_argument);
  ReliabilitySettings alpha = settings(2);
  alpha.tempered_alpha = {-1};
  EXPECT_THROW(compute_reliability(inputs, alpha), std::invalid_argument);
  EXPECT_THROW(compute_reliability(inputs_with({{0, DangerPmf{1, 0, 0, 0, 0}, 0, {1}}}), settings(2)),
               std::invalid_argument);
}

TEST(ReliabilityReport, CsvColumnsPooledRowsAndTheHdf5File) {
  const ReliabilityInputs inputs = inputs_with({{0, DangerPmf{0.2, 0.3, 0.5, 0, 0}, 2, {1, 2, 3}}});
  ReliabilitySettings s = settings(10, {1, 3});
  s.tempered_alpha = {0.9, 0.7, 0.5};
  const ReliabilityTable table = compute_reliability(inputs, s);
  CacheSources surrogate = testing::table_sources("surrogate", "surrogate CNN like VGG-13", "detail", "SVM-rbf", "train");
  surrogate.tempering_file = "t.h5";
  surrogate.tempering_inputs_key = "key";
  const std::string csv = reliability_csv(table, surrogate);
  EXPECT_TRUE(csv.starts_with("modality,words,alpha,tau,n,brier,ece,mean_estimate,mean_outcome,mean_true,vision_source\n"
                              "no-sensor,0,1,1,10,"));
  EXPECT_EQ(testing::line_count(csv), 1 + 7 * 5); // no-sensor, vision, L-1, VL-1, VL-3, VLt-1, VLt-3
  EXPECT_THAT(csv, HasSubstr("\nVLt-3,3,0.5,all,40,"));
  EXPECT_THAT(csv, HasSubstr(",surrogate\n"));
  const std::string text = reliability_text(table, surrogate);
  EXPECT_THAT(text, HasSubstr("a SURROGATE, not a real CNN"));
  EXPECT_THAT(text, HasSubstr("VLt-3"));

  testing::TempDir dir;
  save_reliability(dir / "r.h5", table, surrogate, Provenance{"a", "b", "c", "d"});
  const h5::Node file = h5::Node::open_file(dir / "r.h5");
  h5::require_layout(file, kReliabilityFiletype, kReliabilityVersion);
  EXPECT_EQ(file.string_attribute("vision_source"), "surrogate");
  EXPECT_EQ(read_cache_sources(file).tempering_file, "t.h5");
  EXPECT_EQ(file.string_attribute("prior_name"), "uniform");
  EXPECT_EQ(file.read_strings("modality").size(), 35u);
  EXPECT_EQ(file.read_shaped<std::int64_t>("bin_count", {35, 10}).size(), 350u);
  EXPECT_EQ(file.read_shaped<double>("bin_edges", {11}).back(), 1.0);
  EXPECT_EQ(file.read<std::int32_t>("tau")[4], 0); // the pooled row of no-sensor
}

TEST(ReliabilityInputs, TestImagesWithTheirUsableWords) {
  testing::TempDir dir;
  const Dataset dataset = testing::synthetic_dataset();
  const LanguageCache language = testing::synthetic_language_cache(
      dataset, [](const KeywordTuple& tuple) { return tuple.text == "w0" ? 0 : tuple.rating; });
  VisionRequest request;
  request.like_row = table_one_row(request.like);
  request.folds = 3;
  VisionCache vision = reuse_or_build_vision_cache(dataset, request, dir / "v.h5", false).content;
  const ReliabilityInputs inputs = reliability_inputs(dataset, vision, language);
  const std::vector<std::size_t> test = images_of_split(dataset, Split::test);
  ASSERT_EQ(inputs.images.size(), test.size());
  EXPECT_EQ(inputs.images[0].words.size(), 5u);
  EXPECT_EQ(inputs.images[0].truth, pmf_from_votes(dataset.images()[test[0]].votes));
  vision.prediction[test[0]] = 0;
  EXPECT_THROW(reliability_inputs(dataset, vision, language), UsageError);
}

} // namespace
} // namespace hazsim
