// The `hazsim` binary's data commands: output, exit status and one-line errors.

#include "hazsim/core/paths.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::expect_one_line_error;
using testing::run_hazsim;
using testing::TempDir;

TEST(CliData, VersionNamesRevisionAndBuildOptions) {
  const ProcessResult result = run_hazsim({"--version"});
  EXPECT_EQ(result.exit_status, 0);
  EXPECT_THAT(result.standard_output, StartsWith("hazsim 0."));
  EXPECT_THAT(result.standard_output, HasSubstr("git revision: "));
  EXPECT_THAT(result.standard_output, HasSubstr("OpenMP: on"));
  // What the build has, not a fixed word: the tests are built with the library's MPI setting.
#ifdef HAZSIM_HAVE_MPI
  EXPECT_THAT(result.standard_output, HasSubstr("MPI: on"));
#else
  EXPECT_THAT(result.standard_output, HasSubstr("MPI: off"));
#endif
}

TEST(CliData, InfoJsonHasThePublishedCounts) {
  const ProcessResult result = run_hazsim({"data", "info", "--json", "--dataset", testing::real_dataset_file()});
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  const auto stats = nlohmann::json::parse(result.standard_output);
  EXPECT_EQ(stats["images"], 1002);
  EXPECT_EQ(stats["movies"], 17);
  EXPECT_EQ(stats["scenes"], 74);
  EXPECT_EQ(stats["splits"], nlohmann::json::parse(R"({"train":795,"val":106,"test":101})"));
  EXPECT_EQ(stats["split_scenes"], nlohmann::json::parse(R"({"train":56,"val":10,"test":8})"));
  EXPECT_EQ(stats["keyword_tuples"], 44992);
  EXPECT_EQ(stats["unique_keywords"], 4720);
  EXPECT_EQ(stats["mode_counts"], nlohmann::json::parse("[158, 172, 172, 201, 299]"));
  EXPECT_EQ(stats["images_15_votes"], 991);
  EXPECT_EQ(stats["images_14_votes"], 11);
  EXPECT_EQ(stats["tied_images"], 138);
}

TEST(CliData, ScenesListsTheTestScenesWithTheirDanger) {
  const std::string dataset = testing::real_dataset_file().string();
  const ProcessResult text = run_hazsim({"data", "scenes", "--dataset", dataset});
  ASSERT_EQ(text.exit_status, 0) << text.standard_error;
  EXPECT_THAT(text.standard_output, StartsWith("test scenes of dataset " + dataset + ": 8 scenes, 101 images\n"));
  EXPECT_THAT(text.standard_output, HasSubstr("mean level  mode  D=1  D=2  D=3  D=4  D=5\n"));
  const ProcessResult csv = run_hazsim({"data", "scenes", "--dataset", dataset, "--csv"});
  ASSERT_EQ(csv.exit_status, 0) << csv.standard_error;
  EXPECT_THAT(csv.standard_output, StartsWith("scene,images,mean_level,mode,level_1,level_2,level_3,level_4,level_5\n"));
  EXPECT_EQ(testing::line_count(csv.standard_output), 1 + 8);
  // iros22.toml's intact interior: its 12 images all have ground truth 1.
  EXPECT_THAT(csv.standard_output, ::testing::ContainsRegex("\nTitanic/FancyInterior_59,12,[0-9.e-]+,1,12,0,0,0,0\n"));
  const ProcessResult train = run_hazsim({"data", "scenes", "--dataset", dataset, "--split", "train", "--csv"});
  EXPECT_EQ(testing::line_count(train.standard_output), 1 + 56);
  expect_one_line_error(run_hazsim({"data", "scenes", "--dataset", dataset, "--split", "holdout"}), "--split");
}

TEST(CliData, ATypoOfASubcommandOrAnOptionNamesTheNearestOne) {
  expect_one_line_error(run_hazsim({"swep", "x.toml"}), "; did you mean 'sweep' (not 'swep')?");
  expect_one_line_error(run_hazsim({"data", "scens"}), "did you mean 'scenes' (not 'scens')?");
  expect_one_line_error(run_hazsim({"data", "info", "--jsno"}), "did you mean '--json' (not '--jsno')?");
  const ProcessResult unrelated = run_hazsim({"data", "info", "--colour"});
  EXPECT_EQ(unrelated.exit_status, 2);
  EXPECT_THAT(unrelated.standard_error, ::testing::Not(HasSubstr("did you mean")));
}

TEST(CliData, MissingDatasetFile) {
  TempDir dir;
  expect_one_line_error(run_hazsim({"data", "info", "--dataset", (dir / "none.h5").string()}),
                        "none.h5: no such file");
}

TEST(CliData, TruncatedDatasetFile) {
  TempDir dir;
  testing::truncate_copy(testing::real_dataset_file(), dir / "cut.h5", 100000);
  expect_one_line_error(run_hazsim({"data", "info", "--dataset", (dir / "cut.h5").string()}), "cut.h5: ");
}

TEST(CliData, DatasetOfAnotherLayoutVersion) {
  TempDir dir;
  // An embedding store is an HDF5 file of another filetype; the check names both.
  testing::write_text(dir / "g.txt", "fire 1 2\n");
  ASSERT_EQ(run_hazsim({"data", "embeddings", (dir / "g.txt").string(), "--dim", "2", "--out",
                        (dir / "s.h5").string()}).exit_status, 0);
  expect_one_line_error(run_hazsim({"data", "info", "--dataset", (dir / "s.h5").string()}),
                        "s.h5: is a 'hazsim-embeddings' file, expected 'hazsim-dataset'");
}

TEST(CliData, GloveFileOfTheWrongDimension) {
  TempDir dir;
  testing::write_text(dir / "glove.6B.50d.txt", "fire 1 2 3\n");
  expect_one_line_error(run_hazsim({"data", "embeddings", (dir / "glove.6B.50d.txt").string(), "--out",
                                    (dir / "s.h5").string()}),
                        "glove.6B.50d.txt: line 1: 3 values, expected 100");
  EXPECT_TRUE(fs::is_empty(dir.path()) || !fs::exists(dir / "s.h5"));
}

TEST(CliData, MissingPickle) {
  TempDir dir;
  expect_one_line_error(run_hazsim({"data", "import", (dir / "none.p").string(), "--out", (dir / "d.h5").string()}),
                        "none.p: ");
  EXPECT_FALSE(fs::exists(dir / "d.h5"));
}

TEST(CliData, TruncatedPickleLeavesNoOutput) {
  TempDir dir;
  const auto data = paths::locate_data();
  ASSERT_TRUE(data.has_value());
  testing::truncate_copy(paths::dataset_pickle(data->directory), dir / "cut.p", 5000);
  expect_one_line_error(run_hazsim({"data", "import", (dir / "cut.p").string(), "--out", (dir / "d.h5").string()}),
                        "cut.p: truncated or corrupt pickle");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(CliData, PickleWithAForeignGlobalIsRefused) {
  TempDir dir;
  // protocol 2: GLOBAL 'os system', the argument tuple, REDUCE — loading it would run a command.
  const fs::path marker = dir / "ran";
  const std::string command = "touch " + marker.string();
  std::string pickle = "\x80\x02" "cos\nsystem\n" "X";
  const auto size = static_cast<std::uint32_t>(command.size());
  pickle.append(reinterpret_cast<const char*>(&size), 4);
  pickle += command + "\x85" "R.";
  testing::write_text(dir / "evil.p", pickle);
  expect_one_line_error(run_hazsim({"data", "import", (dir / "evil.p").string(), "--out", (dir / "d.h5").string()}),
                        "evil.p: refusing to load global 'os.system'");
  EXPECT_FALSE(fs::exists(marker));
  EXPECT_FALSE(fs::exists(dir / "d.h5"));
}

TEST(CliData, ImportIsSkippedWhenUpToDate) {
  TempDir dir;
  const auto data = paths::locate_data();
  ASSERT_TRUE(data.has_value());
  const std::string out = (dir / "d.h5").string();
  const std::string pickle = paths::dataset_pickle(data->directory).string();
  const ProcessResult first = run_hazsim({"data", "import", pickle, "--out", out});
  ASSERT_EQ(first.exit_status, 0) << first.standard_error;
  EXPECT_THAT(first.standard_output, HasSubstr("imported"));
  const ProcessResult second = run_hazsim({"data", "import", pickle, "--out", out});
  EXPECT_THAT(second.standard_output, HasSubstr("up to date"));
}

TEST(CliData, BadHazsimDataIsNamed) {
  TempDir dir;
  const ProcessResult result = run_hazsim({"data", "locate"}, {"HAZSIM_DATA=" + dir.path().string()});
  expect_one_line_error(result, "HAZSIM_DATA is set, but this directory has no");
}

TEST(CliData, UnknownOptionsAreUsageErrors) {
  const ProcessResult result = run_hazsim({"data", "info", "--no-such-option"});
  EXPECT_EQ(result.exit_status, 2);
}

} // namespace
} // namespace hazsim
