// `hazsim perceive vision` and `hazsim perceive fusion --table` on the real dataset: output,
// files, exit status and one-line errors. The language cache here is a synthetic stand-in built
// by the test (the real one is `hazsim perceive language`'s); only the plumbing is checked.

#include "hazsim/io/text_file.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include "synthetic_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::expect_one_line_error;
using testing::run_hazsim;
using testing::TempDir;

std::vector<std::string> results_in(const TempDir& dir) { return {"HAZSIM_RESULTS=" + (dir / "results").string()}; }

fs::path stand_in_language_cache(const TempDir& dir) {
  const fs::path file = dir / "language.h5";
  testing::synthetic_language_cache(testing::real_dataset(), [](const KeywordTuple& tuple) { return tuple.rating; }, 9)
      .save(file);
  return file;
}

TEST(CliPerceiveVision, SurrogateIsTheDefaultAndSaysSoEverywhere) {
  TempDir dir;
  const ProcessResult result = run_hazsim({"perceive", "vision"}, results_in(dir));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("written"));
  EXPECT_THAT(result.standard_output, HasSubstr("source: SURROGATE — surrogate CNN (not a real network) like VGG-13"));
  EXPECT_THAT(result.standard_output, HasSubstr("surrogate calibrated on the 101 test images (their votes and Table "
                                                "I's three numbers; no prediction of the paper's)"));
  EXPECT_THAT(result.standard_output, ::testing::ContainsRegex("surrogate, expected over its noise, test +47\\.[0-9] +1\\.2[2-6]"));
  EXPECT_TRUE(fs::exists(dir / "results" / "perception" / "vision_calibration.csv"));
  EXPECT_THAT(result.standard_output, ::testing::ContainsRegex("target: paper's VGG-13 \\(Table I, test\\) +47\\.5 +1\\.24 +79\\.2"));
  EXPECT_THAT(result.standard_output, HasSubstr("surrogate, seed 1, test"));
  EXPECT_THAT(result.standard_output, HasSubstr("l_V (9-fold over the scenes of train+val, truth = mode, surrogate)"));
  const fs::path cache = dir / "results" / "perception" / "vision_cache.h5";
  const VisionCache loaded = VisionCache::load(cache, 1002);
  EXPECT_TRUE(loaded.is_surrogate());
  EXPECT_EQ(loaded.likelihood.per_fold.size(), 9u);

  const ProcessResult again = run_hazsim({"perceive", "vision"}, results_in(dir));
  EXPECT_THAT(again.standard_output, HasSubstr("up to date"));
}

// A command told where to write writes nothing elsewhere: with --out the calibration table goes
// beside the cache, and <results> stays empty (two tests sharing a checkout's results would race).
TEST(CliPerceiveVision, WithOutEverythingGoesBesideTheCache) {
  TempDir dir;
  const ProcessResult result =
      run_hazsim({"perceive", "vision", "--out", (dir / "elsewhere" / "cache.h5").string()}, results_in(dir));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_TRUE(fs::exists(dir / "elsewhere" / "cache.h5"));
  EXPECT_TRUE(fs::exists(dir / "elsewhere" / "vision_calibration.csv"));
  EXPECT_FALSE(fs::exists(dir / "results" / "perception" / "vision_calibration.csv"));
}

TEST(CliPerceiveVision, RefusesUnknownRowsAndConflictingOptions) {
  TempDir dir;
  expect_one_line_error(run_hazsim({"perceive", "vision", "--like", "AlexNet"}, results_in(dir)),
                        "hazsim: error: --like 'AlexNet' is not a row of the paper's Table I (VGG-11, VGG-13");
  const ProcessResult both = run_hazsim({"perceive", "vision", "--import", "x.csv", "--like", "VGG-16"}, results_in(dir));
  EXPECT_EQ(both.exit_status, 2);
  EXPECT_THAT(both.standard_error, HasSubstr("excludes"));
  EXPECT_FALSE(fs::exists(dir / "results"));
}

TEST(CliPerceiveVision, ImportErrorsNameTheLineAndLeaveNoCache) {
  TempDir dir;
  const Dataset& dataset = testing::real_dataset();
  const std::string good = dataset.images()[0].img_path + ",0.1,0.2,0.3,0.2,0.2\n";
  testing::write_text(dir / "unknown.csv", good + "train/nowhere/img0.png,1,0,0,0,0\n");
  expect_one_line_error(run_hazsim({"perceive", "vision", "--import", (dir / "unknown.csv").string()}, results_in(dir)),
                        "unknown.csv: line 2: unknown img_path 'train/nowhere/img0.png'");
  testing::write_text(dir / "negative.csv", "img_path,c1,c2,c3,c4,c5\n" + good + dataset.images()[1].img_path +
                                                ",0.1,-0.2,0.3,0.2,0.2\n");
  expect_one_line_error(run_hazsim({"perceive", "vision", "--import", (dir / "negative.csv").string()}, results_in(dir)),
                        "negative.csv: line 3: c2 = -0.2 is negative");
  expect_one_line_error(run_hazsim({"perceive", "vision", "--import", (dir / "none.csv").string()}, results_in(dir)),
                        "none.csv");
  EXPECT_FALSE(fs::exists(dir / "results" / "perception" / "vision_cache.h5"));
}

TEST(CliPerceiveVision, PartialImportReportsMissingImagesAndFusionRefuses) {
  TempDir dir;
  const Dataset& dataset = testing::real_dataset();
  std::string csv = "img_path,class\n";
  for (const Image& image : dataset.images()) {
    if (image.split != Split::test) {
      csv += image.img_path + "," + std::to_string(image.mode) + "\n";
    }
  }
  testing::write_text(dir / "preds.csv", csv);
  const ProcessResult imported = run_hazsim({"perceive", "vision", "--import", (dir / "preds.csv").string()}, results_in(dir));
  ASSERT_EQ(imported.exit_status, 0) << imported.standard_error;
  EXPECT_THAT(imported.standard_output, HasSubstr("source: imported CNN outputs from preds.csv"));
  EXPECT_THAT(imported.standard_output,
              HasSubstr("images without a prediction: 101 of 1002 (train 0, val 0, test 101); modalities that need "
                        "them refuse to run"));
  EXPECT_THAT(imported.standard_output, HasSubstr("… and 91 more"));
  EXPECT_THAT(imported.standard_output, ::testing::Not(HasSubstr("SURROGATE")));

  const fs::path language = stand_in_language_cache(dir);
  expect_one_line_error(run_hazsim({"perceive", "fusion", "--table", "--language", language.string()}, results_in(dir)),
                        "the fusion table needs a vision prediction for each of its 101 images, but 101 have none");
}

TEST(CliPerceiveFusion, TableWritesTheThreeFilesAndNamesTheSurrogate) {
  TempDir dir;
  ASSERT_EQ(run_hazsim({"perceive", "vision"}, results_in(dir)).exit_status, 0);
  const fs::path language = stand_in_language_cache(dir);
  const ProcessResult result = run_hazsim(
      {"perceive", "fusion", "--table", "--language", language.string(), "--repeats", "20", "--prior", "train+val"},
      results_in(dir));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("Table III (measured): danger of the 101 test images; mean ± sd over "
                                                "R = 20 draws of words (seed 1)"));
  EXPECT_THAT(result.standard_output, HasSubstr("a SURROGATE, not a real CNN"));
  EXPECT_THAT(result.standard_output, HasSubstr("VL-10"));
  const fs::path perception = dir / "results" / "perception";
  const std::string csv = read_file(perception / "fusion_table.csv");
  EXPECT_TRUE(csv.starts_with("modality,words,alpha,top1_mean,top1_sd,rmse_mean,rmse_sd,off1_mean,off1_sd,paper_top1,"
                              "paper_rmse,paper_off1,images_short_of_words,vision_source\nvision,"));
  EXPECT_THAT(csv, HasSubstr(",surrogate\n"));
  EXPECT_EQ(testing::line_count(csv), 13);
  EXPECT_TRUE(fs::exists(perception / "fusion_table.md"));
  EXPECT_TRUE(fs::exists(perception / "fusion_table.h5"));

  // The same request again: the stored table is printed, from the file, as it was.
  const std::vector<std::string> same{"perceive", "fusion", "--table", "--language", language.string(),
                                      "--repeats", "20", "--prior", "train+val"};
  const ProcessResult again = run_hazsim(same, results_in(dir));
  ASSERT_EQ(again.exit_status, 0) << again.standard_error;
  EXPECT_THAT(again.standard_output, ::testing::StartsWith("fusion table: " + (perception / "fusion_table.h5").string() +
                                                           " up to date (inputs key "));
  const auto table_of = [](const std::string& output) {
    const auto begin = output.find("Table III");
    return output.substr(begin, output.rfind("\n\n") - begin);
  };
  EXPECT_EQ(table_of(again.standard_output), table_of(result.standard_output));
  EXPECT_EQ(read_file(perception / "fusion_table.csv"), csv);
  std::vector<std::string> other_seed = same;
  other_seed.insert(other_seed.end(), {"--seed", "3"});
  EXPECT_THAT(run_hazsim(other_seed, results_in(dir)).standard_output, ::testing::Not(HasSubstr("up to date")));
  EXPECT_THAT(run_hazsim(other_seed, results_in(dir)).standard_output, HasSubstr("up to date"));
  other_seed.push_back("--force");
  EXPECT_THAT(run_hazsim(other_seed, results_in(dir)).standard_output, ::testing::Not(HasSubstr("up to date")));
}

TEST(CliPerceiveFusion, PerfectEstimatesOnASyntheticDatasetGiveAPerfectTable) {
  // Every estimate is the image's D̃: every row must score 100 % top-1, RMSE 0, sd 0.
  TempDir dir;
  const Dataset dataset = testing::synthetic_dataset();
  dataset.save(dir / "dataset.h5");
  std::string csv;
  for (const Image& image : dataset.images()) {
    csv += image.img_path + "," + std::to_string(image.mode) + "\n";
  }
  testing::write_text(dir / "perfect.csv", csv);
  const std::string data = (dir / "dataset.h5").string();
  ASSERT_EQ(run_hazsim({"perceive", "vision", "--dataset", data, "--import", (dir / "perfect.csv").string(), "--folds",
                        "3", "--out", (dir / "v.h5").string()})
                .exit_status,
            0);
  testing::synthetic_language_cache(dataset, [&](const KeywordTuple& tuple) { return dataset.images()[tuple.image].mode; })
      .save(dir / "l.h5");
  const ProcessResult result =
      run_hazsim({"perceive", "fusion", "--table", "--dataset", data, "--vision", (dir / "v.h5").string(), "--language",
                  (dir / "l.h5").string(), "--repeats", "7", "--max-words", "8", "--out", (dir / "table").string()},
                 results_in(dir)); // not the user's default tempering file
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, ::testing::Not(HasSubstr("SURROGATE")));
  const std::string table = read_file(dir / "table" / "fusion_table.csv");
  EXPECT_EQ(testing::line_count(table), 1 + 2 + 8);
  // modality, words, α, top-1 mean and sd, RMSE mean and sd, off-by-1 mean and sd: exactly perfect.
  EXPECT_THAT(table, HasSubstr("\nvision,0,1,100,0,0,0,100,0,47.5,1.24,79.2,,import\n"));
  EXPECT_THAT(table, HasSubstr("\nlanguage,1,1,100,0,0,0,100,0,37.6,1.63,68.5,0,import\n"));
  EXPECT_THAT(table, HasSubstr("\nVL-8,8,1,100,0,0,0,100,0,,,,16,import\n"));
  // 6 words per image: VL-7 and VL-8 say all 6 for each of the 16 test images.
  EXPECT_THAT(result.standard_output, ::testing::ContainsRegex("VL-7 .* 16\n"));
}

TEST(CliPerceiveFusion, RefusesWhatItCannotDo) {
  TempDir dir;
  expect_one_line_error(run_hazsim({"perceive", "fusion"}, results_in(dir)), "pass --table");
  expect_one_line_error(run_hazsim({"perceive", "fusion", "--table"}, results_in(dir)),
                        "no vision cache at " + (dir / "results" / "perception" / "vision_cache.h5").string() +
                            ": run `hazsim perceive vision` first");
  ASSERT_EQ(run_hazsim({"perceive", "vision"}, results_in(dir)).exit_status, 0);
  expect_one_line_error(run_hazsim({"perceive", "fusion", "--table"}, results_in(dir)),
                        "no language cache at");
  const fs::path language = stand_in_language_cache(dir);
  for (const std::string prior : {"0.5,0.5", "1,2,3,4,5,6", "1,0,1,1,1", "flat"}) {
    expect_one_line_error(
        run_hazsim({"perceive", "fusion", "--table", "--language", language.string(), "--prior", prior}, results_in(dir)),
        "--prior '" + prior + "'");
  }
}

} // namespace
} // namespace hazsim
