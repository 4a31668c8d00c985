// `hazsim perceive tempering`, the VLt rows of `hazsim perceive fusion --table` and
// `hazsim perceive reliability` on the synthetic dataset (fast): output, files, staleness and
// one-line errors.

#include "hazsim/io/text_file.hpp"

#include "synthetic_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::expect_one_line_error;
using testing::run_hazsim;
using testing::TempDir;

// The synthetic dataset, a surrogate vision cache (seed 1, and seed 2 for a second one) and a
// language cache whose words predict their annotator's rating (w0 out of vocabulary).
struct SyntheticWorld {
  TempDir dir;
  std::string dataset = (dir / "dataset.h5").string();
  std::string vision = (dir / "v.h5").string();
  std::string other_vision = (dir / "v2.h5").string();
  std::string language = (dir / "l.h5").string();
  std::vector<std::string> environment{"HAZSIM_RESULTS=" + (dir / "results").string()};

  SyntheticWorld() {
    const Dataset data = testing::synthetic_dataset();
    data.save(dataset);
    for (const auto& [file, seed] : {std::pair{vision, "1"}, std::pair{other_vision, "2"}}) {
      const ProcessResult built =
          run_hazsim({"perceive", "vision", "--dataset", dataset, "--folds", "3", "--seed", seed, "--out", file});
      EXPECT_EQ(built.exit_status, 0) << built.standard_error;
    }
    testing::synthetic_language_cache(data, [](const KeywordTuple& tuple) { return tuple.text == "w0" ? 0 : tuple.rating; })
        .save(language);
  }
  ProcessResult run(std::vector<std::string> arguments, const std::string& vision_file = "") const {
    arguments.insert(arguments.end(), {"--dataset", dataset, "--vision", vision_file.empty() ? vision : vision_file,
                                       "--language", language});
    return run_hazsim(arguments, environment);
  }
  fs::path perception() const { return dir / "results" / "perception"; }
};

TEST(CliPerceiveTempering, FitsOncePrintsTheTableAndRefitsWhenASettingChanges) {
  SyntheticWorld world;
  const ProcessResult fitted = world.run({"perceive", "tempering", "--draws", "3", "--max-words", "4"});
  ASSERT_EQ(fitted.exit_status, 0) << fitted.standard_error;
  const std::string file = (world.perception() / "fusion_tempering.h5").string();
  EXPECT_THAT(fitted.standard_output, HasSubstr("fusion tempering: " + file + " written"));
  EXPECT_THAT(fitted.standard_output, HasSubstr("SURROGATE — surrogate CNN like VGG-13"));
  EXPECT_THAT(fitted.standard_output, HasSubstr(world.language));
  EXPECT_THAT(fitted.standard_output, HasSubstr("3-fold over the train+val scenes"));
  EXPECT_THAT(fitted.standard_output, HasSubstr("log-loss at α_k"));
  EXPECT_THAT(fitted.standard_output, ::testing::ContainsRegex("\n4 +[0-9.]+ +72 "));
  EXPECT_TRUE(fs::exists(file));
  const ProcessResult again = world.run({"perceive", "tempering", "--draws", "3", "--max-words", "4"});
  ASSERT_EQ(again.exit_status, 0);
  EXPECT_THAT(again.standard_output, HasSubstr(" up to date"));
  const ProcessResult changed = world.run({"perceive", "tempering", "--draws", "4", "--max-words", "9"});
  EXPECT_THAT(changed.standard_output, HasSubstr(" written"));
  EXPECT_THAT(changed.standard_output, HasSubstr("no fit image has more than 5 usable words"));
  expect_one_line_error(world.run({"perceive", "tempering", "--prior", "test-mean"}), "--prior 'test-mean'");
  expect_one_line_error(world.run({"perceive", "tempering", "--prior", "1,2"}), "--prior '1,2'");
  EXPECT_EQ(world.run({"perceive", "tempering", "--draws", "0"}).exit_status, 2);
}

TEST(CliPerceiveTempering, TheFusionTableGainsVltRowsOnlyFromAFittingFile) {
  SyntheticWorld world;
  const ProcessResult plain =
      world.run({"perceive", "fusion", "--table", "--repeats", "5", "--max-words", "8", "--out", (world.dir / "a").string()});
  ASSERT_EQ(plain.exit_status, 0) << plain.standard_error;
  EXPECT_THAT(plain.standard_output, HasSubstr("no VLt rows — no tempering file at"));
  const std::string plain_csv = read_file(world.dir / "a" / "fusion_table.csv");
  EXPECT_EQ(testing::line_count(plain_csv), 1 + 2 + 8);

  ASSERT_EQ(world.run({"perceive", "tempering", "--draws", "3", "--max-words", "4"}).exit_status, 0);
  const ProcessResult tempered =
      world.run({"perceive", "fusion", "--table", "--repeats", "5", "--max-words", "8", "--out", (world.dir / "b").string()});
  ASSERT_EQ(tempered.exit_status, 0) << tempered.standard_error;
  // The file as provenance records it, the same in every checkout (core/paths.hpp, portable).
  EXPECT_THAT(tempered.standard_output, HasSubstr("α from <results>/perception/fusion_tempering.h5"));
  const std::string csv = read_file(world.dir / "b" / "fusion_table.csv");
  EXPECT_EQ(testing::line_count(csv), 1 + 2 + 8 + 4);
  EXPECT_TRUE(csv.starts_with(plain_csv)); // the other rows are unchanged
  EXPECT_THAT(csv, HasSubstr("\nVLt-4,"));
  EXPECT_THAT(csv, Not(HasSubstr("\nVLt-5,")));

  // Another vision cache: the default file is stale (a note, no VLt rows); named, it is an error.
  const ProcessResult stale = world.run(
      {"perceive", "fusion", "--table", "--repeats", "5", "--out", (world.dir / "c").string()}, world.other_vision);
  ASSERT_EQ(stale.exit_status, 0) << stale.standard_error;
  EXPECT_THAT(stale.standard_output, HasSubstr("is stale (fitted on another vision cache"));
  EXPECT_EQ(testing::line_count(read_file(world.dir / "c" / "fusion_table.csv")), 1 + 2 + 10);
  expect_one_line_error(world.run({"perceive", "fusion", "--table", "--tempering",
                                   (world.perception() / "fusion_tempering.h5").string()},
                                  world.other_vision),
                        "fitted on another vision cache");
  expect_one_line_error(world.run({"perceive", "fusion", "--table", "--tempering", world.language}),
                        "is a 'hazsim-language-cache' file, expected 'hazsim-fusion-tempering'");
}

TEST(CliPerceiveReliability, WritesTheCsvAndTheDiagramFile) {
  SyntheticWorld world;
  ASSERT_EQ(world.run({"perceive", "tempering", "--draws", "3", "--max-words", "4"}).exit_status, 0);
  const ProcessResult result =
      world.run({"perceive", "reliability", "--words", "1,3,5", "--draws", "6", "--prior", "test-mean"});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("a SURROGATE, not a real CNN"));
  EXPECT_THAT(result.standard_output, HasSubstr("prior test-mean"));
  EXPECT_THAT(result.standard_output, HasSubstr("no α fitted for k = 5"));
  const std::string csv = read_file(world.perception() / "reliability.csv");
  EXPECT_TRUE(csv.starts_with("modality,words,alpha,tau,n,brier,ece,mean_estimate,mean_outcome,mean_true,"
                              "vision_source\nno-sensor,0,1,1,96,"));
  // no-sensor, vision, L-1, VL-1, VL-3, VL-5, VLt-1, VLt-3: 4 τ and the pooled row each.
  EXPECT_EQ(testing::line_count(csv), 1 + 8 * 5);
  EXPECT_THAT(csv, HasSubstr("\nVLt-3,3,"));
  EXPECT_THAT(csv, HasSubstr(",all,384,"));
  EXPECT_TRUE(fs::exists(world.perception() / "reliability.h5"));
  expect_one_line_error(world.run({"perceive", "reliability", "--words", "1,x"}), "--words '1,x'");
  expect_one_line_error(world.run({"perceive", "reliability", "--words", "0"}), "--words '0'");
  expect_one_line_error(world.run({"perceive", "reliability", "--prior", "flat"}), "--prior 'flat'");
}

} // namespace
} // namespace hazsim
