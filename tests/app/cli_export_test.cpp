// `hazsim export`: both tables of a sweep through the command line, its one-line refusals that leave
// no file, and the paired comparison docs/data-formats.md describes — scenarios/iros22-with-spatial.toml
// swept beside scenarios/iros22.toml gives iros22's records, run by run, in iros22's cells.

#include "hazsim/io/text_file.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include "export_readers.hpp"
#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::expect_one_line_error;
using testing::query;
using testing::run_hazsim;
using testing::SmallInputs;

std::vector<std::string> with_inputs(std::vector<std::string> arguments, const ExperimentFiles& files) {
  arguments.insert(arguments.end(), {"--dataset", files.dataset, "--language-cache", files.language_cache,
                                     "--vision-cache", files.vision_cache});
  return arguments;
}

fs::path sweep(const SmallInputs& inputs, const std::string& records = "all") {
  const fs::path out = inputs.dir / ("sweep-" + records);
  const ProcessResult swept = run_hazsim(with_inputs(
      {"sweep", inputs.write_scenario(inputs.scenario_text()).string(), "--out", out.string(), "--records", records},
      inputs.files));
  EXPECT_EQ(swept.exit_status, 0) << swept.standard_error;
  return out / "results.h5";
}

std::vector<std::string> files_in(const fs::path& directory) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(directory)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(CliExport, WritesTheRecordsAndTheSummaryAndSaysWhere) {
  SmallInputs inputs;
  const fs::path results = sweep(inputs);
  fs::create_directories(inputs.dir / "export");
  const std::string out = (inputs.dir / "export" / "small.csv").string();
  const ProcessResult csv = run_hazsim({"export", results.string(), "--format", "csv", "--out", out});
  ASSERT_EQ(csv.exit_status, 0) << csv.standard_error;
  EXPECT_THAT(csv.standard_output, HasSubstr("records: 560 rows (cells × runs)\nsummary: 14 rows (cells)\n"));
  EXPECT_THAT(csv.standard_output, HasSubstr("written: " + out + "\n"));
  EXPECT_EQ(testing::line_count(read_file(out)), 1 + 14 * 40);
  EXPECT_EQ(read_file(inputs.dir / "export" / "small-summary.csv").substr(0, 40),
            read_file(results.parent_path() / "summary.csv").substr(0, 40)); // summary.csv's header
  const std::string database = (inputs.dir / "export" / "small.db").string();
  const ProcessResult sqlite = run_hazsim({"export", results.string(), "--format", "sqlite", "--out", database});
  ASSERT_EQ(sqlite.exit_status, 0) << sqlite.standard_error;
  EXPECT_EQ(query(database, "SELECT count(*) FROM records"), (testing::Rows{{"560"}}));
  EXPECT_EQ(query(database, "SELECT count(*) FROM summary"), (testing::Rows{{"14"}}));
  EXPECT_EQ(files_in(inputs.dir / "export"), (std::vector<std::string>{"small-summary.csv", "small.csv", "small.db"}));
}

TEST(CliExport, RefusalsAreOneLineAndWriteNothing) {
  SmallInputs inputs;
  const fs::path results = sweep(inputs);
  const fs::path none = sweep(inputs, "none");
  fs::create_directories(inputs.dir / "export");
  const std::string out = (inputs.dir / "export" / "x.out").string();
  testing::write_text(inputs.dir / "notes.h5", "not HDF5\n");
  expect_one_line_error(run_hazsim({"export", (inputs.dir / "notes.h5").string(), "--format", "csv", "--out", out}),
                        "notes.h5: ");
  expect_one_line_error(run_hazsim({"export", inputs.files.dataset, "--format", "sqlite", "--out", out}),
                        "expected 'hazsim-results'");
  expect_one_line_error(run_hazsim({"export", none.string(), "--format", "csv", "--out", out}),
                        none.string() + ": records: the file has no per-run records (records \"none\"): only its "
                                        "summary can be exported (--summary-only)");
  expect_one_line_error(run_hazsim({"export", results.string(), "--format", "xlsx", "--out", out}), "--format");
  expect_one_line_error(run_hazsim({"export", results.string(), "--format", "csv", "--out",
                                    (inputs.dir / "missing" / "x.csv").string()}),
                        "x.csv: the directory " + (inputs.dir / "missing").string() + " does not exist");
  expect_one_line_error(run_hazsim({"export", results.string(), "--out", out}), "--format is required");
  EXPECT_EQ(files_in(inputs.dir / "export"), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(inputs.dir / "missing"));
  const ProcessResult summary = run_hazsim({"export", none.string(), "--format", "csv", "--out", out, "--summary-only"});
  ASSERT_EQ(summary.exit_status, 0) << summary.standard_error;
  EXPECT_EQ(files_in(inputs.dir / "export"), std::vector<std::string>{"x.out"});
  EXPECT_EQ(testing::line_count(read_file(out)), 1 + 14);
}

// Caches for the real dataset that need no fitting: words are classified as their annotator's
// rating, the vision estimate is the image's ground truth.
ExperimentFiles synthetic_caches_for_the_real_dataset(const testing::TempDir& dir) {
  const Dataset& dataset = testing::real_dataset();
  testing::small_language_cache(dataset).save(dir / "language.h5");
  VisionCache vision;
  for (const Image& image : dataset.images()) {
    vision.prediction.push_back(static_cast<std::int8_t>(image.mode));
    vision.confidence.push_back(testing::one_hot(image.mode));
  }
  vision.likelihood = testing::diagonal_likelihood(0.7);
  vision.source = "surrogate";
  vision.source_detail = "synthetic test cache";
  vision.provenance = Provenance{dataset.source_sha256(), "", "test", "vision-key"};
  vision.save(dir / "vision.h5");
  return {testing::real_dataset_file().string(), (dir / "language.h5").string(), (dir / "vision.h5").string(), ""};
}

TEST(CliExport, Iros22WithSpatialRepeatsIros22sRecordsRunByRun) {
  testing::TempDir dir;
  const ExperimentFiles files = synthetic_caches_for_the_real_dataset(dir);
  const fs::path scenarios = fs::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "scenarios";
  for (const std::string name : {"iros22", "iros22-with-spatial"}) {
    const fs::path out = dir / name;
    const ProcessResult swept = run_hazsim(with_inputs(
        {"sweep", (scenarios / (name + ".toml")).string(), "--out", out.string(), "--runs", "3", "--quiet"}, files));
    ASSERT_EQ(swept.exit_status, 0) << swept.standard_error;
    const ProcessResult exported = run_hazsim(
        {"export", (out / "results.h5").string(), "--format", "sqlite", "--out", (dir / (name + ".db")).string()});
    ASSERT_EQ(exported.exit_status, 0) << exported.standard_error;
  }
  const fs::path iros22 = dir / "iros22.db";
  EXPECT_EQ(query(iros22, "SELECT count(*) FROM records"), (testing::Rows{{"192"}})); // 64 cells × 3 runs
  // The query of docs/data-formats.md: both sweeps side by side, paired on the cell and the run.
  const std::string attach = "ATTACH DATABASE '" + (dir / "iros22-with-spatial.db").string() + "' AS spatial";
  EXPECT_EQ(query(iros22, "SELECT count(*) FROM spatial.records", attach), (testing::Rows{{"240"}}));
  EXPECT_EQ(query(iros22, R"(
    SELECT count(*) FROM records AS a JOIN spatial.records AS b USING (planner, modality, tau, run)
    WHERE a.cell = b.cell AND a.start = b.start AND a.success = b.success AND a."end" = b."end"
      AND a.steps = b.steps AND a.replans = b.replans AND a.time = b.time
      AND a.path_length = b.path_length AND a.final_vertex = b.final_vertex)",
                  attach),
            (testing::Rows{{"192"}}));
  EXPECT_EQ(query(iros22, "SELECT planner, modality FROM spatial.records WHERE cell >= 64 AND run = 0 AND tau = 1 ORDER BY cell",
                  attach),
            (testing::Rows{{"spatial", "no-sensor"}, {"spatial", "vision"}, {"spatial", "VL-10"}, {"spatial", "oracle"}}));
}

} // namespace
} // namespace hazsim
