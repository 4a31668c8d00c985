// The exported tables of a finished sweep: the CSV files and the SQLite database hold exactly every
// record of results.h5 and the rows of its summary.csv, in the same columns, and a refused export
// leaves no file.

#include "hazsim/results/results_export.hpp"

#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/resumable_sweep.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "export_readers.hpp"
#include "metered_planner.hpp"
#include "sim_fixtures.hpp"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::input_error_message;
using testing::parse_csv;
using testing::query;
using testing::SmallInputs;
namespace fs = std::filesystem;

// A label that needs quoting, a planner without metrics and one with them.
constexpr const char* kPlanners = R"(
[[planners]]
name = "risk-aware"
label = "risk-aware, \"tuned\""
modalities = ["no-sensor", "VL-2"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "metered"
modalities = ["no-sensor", "VL-2"]
)";
constexpr std::size_t kCells = 10; // (2 + 1 + 2) modalities × τ 2, 4
constexpr std::uint64_t kRuns = 25;

const std::vector<std::string> kRecordColumns{
    "cell", "planner", "planner_name", "modality", "tau", "run", "start", "success", "end", "steps", "replans",
    "time", "path_length", "final_vertex", "metric_calls", "metric_draws", "metric_steps_told"};

class ResultsExportTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = testing::builtins_and_metered();

  // A sweep as `hazsim sweep` makes it: results.h5, summary.csv and summary.md in `out`.
  fs::path sweep(RecordsMode records = RecordsMode::all) {
    const auto loaded = load_experiment(inputs.write_scenario(inputs.scenario_text(kPlanners)), inputs.files,
                                        registry, {.runs = kRuns, .records = records});
    ResumableSweepOptions options;
    options.directory = inputs.dir / "out";
    return run_resumable_sweep(*loaded->experiment, registry, options).results;
  }

  ExportOutcome export_to(const fs::path& results, ExportFormat format, const std::string& name,
                          bool summary_only = false) {
    fs::create_directories(inputs.dir / "export");
    return export_results({results, format, inputs.dir / "export" / name, summary_only});
  }

  std::vector<std::string> exported_files() const {
    std::vector<std::string> names;
    if (fs::exists(inputs.dir / "export")) {
      for (const auto& entry : fs::directory_iterator(inputs.dir / "export")) {
        names.push_back(entry.path().filename().string());
      }
    }
    std::sort(names.begin(), names.end());
    return names;
  }
};

// results.h5's records, [run, cell], for comparisons.
struct StoredRecords {
  explicit StoredRecords(const fs::path& file) {
    const h5::Node root = h5::Node::open_file(file);
    const h5::Node runs = root.group("runs");
    ids = root.group("map").read_strings("id");
    planner = root.group("cells").read_strings("planner");
    start = runs.read_shaped<std::uint32_t>("start", {kRuns});
    end = runs.read_shaped<std::uint8_t>("end", {kRuns, kCells});
    steps = runs.read_shaped<std::uint32_t>("steps", {kRuns, kCells});
    replans = runs.read_shaped<std::uint32_t>("replans", {kRuns, kCells});
    final_vertex = runs.read_shaped<std::uint32_t>("final_vertex", {kRuns, kCells});
    time = runs.read_shaped<double>("time", {kRuns, kCells});
    length = runs.read_shaped<double>("path_length", {kRuns, kCells});
  }
  std::vector<std::string> ids, planner;
  std::vector<std::uint32_t> start, steps, replans, final_vertex;
  std::vector<std::uint8_t> end;
  std::vector<double> time, length;
};

const char* end_name(std::uint8_t end) {
  static const char* names[] = {"exit", "hazard", "step-cap", "stranded"};
  return names[end];
}

TEST_F(ResultsExportTest, CsvHoldsEveryRecordAsResultsH5HasIt) {
  const fs::path results = sweep();
  const ExportOutcome outcome = export_to(results, ExportFormat::csv, "small.csv");
  EXPECT_EQ(outcome.record_rows, kCells * kRuns);
  EXPECT_EQ(exported_files(), (std::vector<std::string>{"small-summary.csv", "small.csv"}));
  const auto rows = parse_csv(read_file(inputs.dir / "export" / "small.csv"));
  ASSERT_EQ(rows.size(), 1 + kCells * kRuns);
  EXPECT_EQ(rows[0], kRecordColumns);
  const StoredRecords stored(results);
  EXPECT_EQ(stored.planner[0], "risk-aware, \"tuned\"");
  for (std::size_t c = 0; c < kCells; ++c) {
    const std::vector<double> calls = c >= 6 ? read_metric_column(results, c, "calls") : std::vector<double>{};
    for (std::size_t r = 0; r < kRuns; ++r) {
      const auto& row = rows[1 + c * kRuns + r];
      const std::size_t at = r * kCells + c;
      ASSERT_EQ(row.size(), kRecordColumns.size());
      EXPECT_EQ(row[0], std::to_string(c));
      EXPECT_EQ(row[1], stored.planner[c]); // quoted on the way out, the same text on the way in
      EXPECT_EQ(row[5], std::to_string(r));
      EXPECT_EQ(row[6], stored.ids[stored.start[r]]);
      EXPECT_EQ(row[7], stored.end[at] == 0 ? "1" : "0");
      EXPECT_EQ(row[8], end_name(stored.end[at]));
      EXPECT_EQ(row[9], std::to_string(stored.steps[at]));
      EXPECT_EQ(row[10], std::to_string(stored.replans[at]));
      EXPECT_EQ(std::stod(row[11]), stored.time[at]); // the shortest text that reads back as the same double
      EXPECT_EQ(std::stod(row[12]), stored.length[at]);
      EXPECT_EQ(row[13], stored.ids[stored.final_vertex[at]]);
      if (c >= 6) {
        EXPECT_EQ(std::stod(row[14]), calls[r]);
      } else {
        EXPECT_EQ(row[14], ""); // NULL: this cell's planner has no metric `calls`
      }
    }
  }
}

TEST_F(ResultsExportTest, SqliteHoldsTheSameRecordsInTypedColumns) {
  const fs::path results = sweep();
  export_to(results, ExportFormat::sqlite, "small.db");
  EXPECT_EQ(exported_files(), (std::vector<std::string>{"small.db"})); // no journal or temporary left
  const fs::path database = inputs.dir / "export" / "small.db";
  EXPECT_EQ(query(database, "SELECT count(*) FROM records"), (testing::Rows{{std::to_string(kCells * kRuns)}}));
  EXPECT_EQ(query(database, "SELECT count(*) FROM records WHERE metric_calls IS NULL"),
            (testing::Rows{{std::to_string(6 * kRuns)}}));
  EXPECT_EQ(query(database, "SELECT DISTINCT typeof(cell), typeof(planner), typeof(success), typeof(time), "
                            "typeof(path_length), typeof(\"end\") FROM records"),
            (testing::Rows{{"integer", "text", "integer", "real", "real", "text"}}));
  const testing::Rows rows = query(database, "SELECT cell, planner, run, start, success, \"end\", steps, replans, "
                                             "time, path_length, final_vertex FROM records ORDER BY cell, run");
  ASSERT_EQ(rows.size(), kCells * kRuns);
  const StoredRecords stored(results);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::size_t c = i / kRuns, r = i % kRuns, at = r * kCells + c;
    EXPECT_EQ(rows[i][0], std::to_string(c));
    EXPECT_EQ(rows[i][1], stored.planner[c]);
    EXPECT_EQ(rows[i][3], stored.ids[stored.start[r]]);
    EXPECT_EQ(rows[i][5], end_name(stored.end[at]));
    EXPECT_EQ(rows[i][6], std::to_string(stored.steps[at]));
    EXPECT_EQ(rows[i][10], stored.ids[stored.final_vertex[at]]);
  }
  // Reals as the doubles SQLite stores, not as its text of them.
  const std::vector<double> time = testing::query_doubles(database, "SELECT time FROM records ORDER BY cell, run");
  const std::vector<double> length =
      testing::query_doubles(database, "SELECT path_length FROM records ORDER BY cell, run");
  ASSERT_EQ(time.size(), kCells * kRuns);
  for (std::size_t i = 0; i < time.size(); ++i) {
    const std::size_t at = (i % kRuns) * kCells + i / kRuns;
    EXPECT_EQ(time[i], stored.time[at]);
    EXPECT_EQ(length[i], stored.length[at]);
  }
}

TEST_F(ResultsExportTest, SummaryIsTheSweepsSummaryCsvInBothFormats) {
  const fs::path results = sweep();
  export_to(results, ExportFormat::csv, "small.csv");
  export_to(results, ExportFormat::sqlite, "small.db");
  const auto expected = parse_csv(read_file(inputs.dir / "out" / "summary.csv"));
  const auto exported = parse_csv(read_file(inputs.dir / "export" / "small-summary.csv"));
  ASSERT_EQ(expected.size(), 1 + kCells);
  ASSERT_EQ(exported.size(), expected.size());
  EXPECT_EQ(exported[0], expected[0]); // summary.csv's header
  const fs::path database = inputs.dir / "export" / "small.db";
  const testing::Rows texts =
      query(database, "SELECT planner, modality, tau, runs, successes, vision_source FROM summary ORDER BY rowid");
  ASSERT_EQ(texts.size(), kCells);
  for (std::size_t c = 0; c < kCells; ++c) {
    const auto& want = expected[1 + c];
    const std::vector<std::string> database_row{texts[c][0], texts[c][1], texts[c][2], texts[c][3], texts[c][4],
                                                "", "", "", "", "", texts[c][5]};
    for (const auto& row : {exported[1 + c], database_row}) {
      for (std::size_t k : {0, 1, 2, 3, 4, 10}) {
        EXPECT_EQ(row[k], want[k]) << "cell " << c << ", column " << expected[0][k];
      }
    }
    // summary.csv and the export are one table: every bit of every rate.
    for (std::size_t k : {5, 6, 7, 8, 9}) {
      EXPECT_EQ(exported[1 + c][k], want[k]) << "cell " << c;
    }
  }
  for (const auto& [k, column] : {std::pair{5, "rate"}, std::pair{6, "ci_low"}, std::pair{7, "ci_high"},
                                  std::pair{8, "cs_low"}, std::pair{9, "cs_high"}}) {
    const std::vector<double> values = testing::query_doubles(database, fmt::format("SELECT {} FROM summary ORDER BY rowid", column));
    ASSERT_EQ(values.size(), kCells);
    for (std::size_t c = 0; c < kCells; ++c) {
      EXPECT_EQ(values[c], std::stod(exported[1 + c][static_cast<std::size_t>(k)])) << column << ", cell " << c;
    }
  }
}

TEST_F(ResultsExportTest, ASweepWithoutRecordsExportsItsSummaryOnly) {
  const fs::path results = sweep(RecordsMode::none);
  for (ExportFormat format : {ExportFormat::csv, ExportFormat::sqlite}) {
    EXPECT_THAT(input_error_message([&] { export_to(results, format, "small.out"); }),
                HasSubstr(results.string() + ": records: the file has no per-run records"));
  }
  EXPECT_EQ(exported_files(), std::vector<std::string>{});
  export_to(results, ExportFormat::csv, "summary.csv", true);
  EXPECT_EQ(read_file(inputs.dir / "export" / "summary.csv").substr(0, 9), "planner,m");
  EXPECT_EQ(parse_csv(read_file(inputs.dir / "export" / "summary.csv")).size(), 1 + kCells);
  export_to(results, ExportFormat::sqlite, "summary.db", true);
  EXPECT_EQ(query(inputs.dir / "export" / "summary.db", "SELECT name FROM sqlite_master WHERE type = 'table'"),
            (testing::Rows{{"summary"}}));
  EXPECT_EQ(exported_files(), (std::vector<std::string>{"summary.csv", "summary.db"}));
}

TEST_F(ResultsExportTest, RefusesAMissingDirectoryOrAFileThatIsNoResultsAndWritesNothing) {
  const fs::path results = sweep();
  const fs::path nowhere = inputs.dir / "no" / "such" / "records.csv";
  EXPECT_THAT(input_error_message([&] { export_results({results, ExportFormat::csv, nowhere, false}); }),
              HasSubstr("does not exist"));
  EXPECT_FALSE(fs::exists(inputs.dir / "no"));
  EXPECT_THAT(input_error_message([&] { export_to(inputs.dir / "dataset.h5", ExportFormat::sqlite, "x.db"); }),
              HasSubstr("expected 'hazsim-results'"));
  EXPECT_EQ(exported_files(), std::vector<std::string>{});
}

TEST(SummaryCsvPath, AddsSummaryToTheStem) {
  EXPECT_EQ(summary_csv_path("out/iros22.csv"), fs::path("out/iros22-summary.csv"));
  EXPECT_EQ(summary_csv_path("records"), fs::path("records-summary"));
  EXPECT_EQ(summary_csv_path("a.b/records.tsv"), fs::path("a.b/records-summary.tsv"));
}

} // namespace
} // namespace hazsim
