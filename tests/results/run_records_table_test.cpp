// Every run's record of a results.h5 as one cell-major table: the rows are results.h5's records
// transposed, the metrics one column per name over all cells, and a results.h5 without records is
// refused naming the file.

#include "hazsim/results/run_records_table.hpp"

#include "hazsim/io/h5.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/results/sweep_summary.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "metered_planner.hpp"
#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::input_error_message;
using testing::SmallInputs;
namespace fs = std::filesystem;

class RunRecordsTableTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  // Two planners with the same metric names, on different cells.
  PlannerRegistry registry = testing::builtins_and_metered({"metered", "metered-too"});

  // A sweep of 25 runs of the scenario `text` (default: the diamond with `planners`).
  fs::path sweep(const std::string& planners, std::optional<RecordsMode> records = std::nullopt,
                 const std::string& text = "") {
    const auto loaded = load_experiment(inputs.write_scenario(text.empty() ? inputs.scenario_text(planners) : text),
                                        inputs.files, registry, {.runs = 25, .records = records});
    const fs::path file = inputs.dir / "out" / "results.h5";
    ResultsWriter writer(file, *loaded->experiment);
    SweepOptions options;
    options.sink = &writer;
    options.block_runs = 10;
    writer.finish(summarise_cells(*loaded->experiment, run_sweep(*loaded->experiment, registry, options)));
    return file;
  }
};

TEST_F(RunRecordsTableTest, HoldsResultsRecordsCellMajor) {
  // The burning grid: missions end in more than one way, so a row in the wrong place would show.
  const fs::path file = sweep("", std::nullopt, testing::fire_grid_scenario(inputs, SmallInputs::kPlanners));
  const RunRecordsTable table = read_run_records(file);
  const h5::Node root = h5::Node::open_file(file);
  const h5::Node runs = root.group("runs");
  const std::size_t cells = 21; // (6 + 1) modalities × τ 2, 3, 4
  ASSERT_EQ(table.cell_count(), cells);
  ASSERT_EQ(table.runs, 25u);
  ASSERT_EQ(table.row_count(), cells * 25);
  EXPECT_EQ(table.cell_planner, root.group("cells").read_strings("planner"));
  EXPECT_EQ(table.cell_planner_name, root.group("cells").read_strings("planner_name"));
  EXPECT_EQ(table.cell_modality, root.group("cells").read_strings("modality"));
  EXPECT_EQ(table.cell_tau, root.group("cells").read_shaped<std::int32_t>("tau", {cells}));
  EXPECT_EQ(table.vertex_ids, root.group("map").read_strings("id"));
  EXPECT_EQ(table.vertex_ids.size(), 144u);
  EXPECT_EQ(table.start, runs.read_shaped<std::uint32_t>("start", {25}));
  const auto end = runs.read_shaped<std::uint8_t>("end", {25, cells});
  const auto steps = runs.read_shaped<std::uint32_t>("steps", {25, cells});
  const auto time = runs.read_shaped<double>("time", {25, cells});
  const auto length = runs.read_shaped<double>("path_length", {25, cells});
  const auto final_vertex = runs.read_shaped<std::uint32_t>("final_vertex", {25, cells});
  const auto replans = runs.read_shaped<std::uint32_t>("replans", {25, cells});
  std::set<std::uint8_t> ends;
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::size_t r = 0; r < 25; ++r) {
      const std::size_t row = c * 25 + r, stored = r * cells + c;
      EXPECT_EQ(table.end[row], end[stored]);
      EXPECT_EQ(table.success[row], end[stored] == 0 ? 1 : 0);
      EXPECT_EQ(table.steps[row], steps[stored]);
      EXPECT_EQ(table.replans[row], replans[stored]);
      EXPECT_EQ(table.time[row], time[stored]);
      EXPECT_EQ(table.path_length[row], length[stored]);
      EXPECT_EQ(table.final_vertex[row], final_vertex[stored]);
      ends.insert(table.end[row]);
    }
  }
  EXPECT_GE(ends.size(), 2u); // missions that got out and missions that did not: the rows are not all alike
  EXPECT_TRUE(table.metrics.empty()); // no planner here declares metrics
}

TEST_F(RunRecordsTableTest, MetricsAreOneColumnPerNameAbsentWhereACellHasNone) {
  const std::string planners = std::string(SmallInputs::kPlanners) + testing::kMeteredPlanner +
                               "\n[[planners]]\nname = \"metered-too\"\nmodalities = [\"oracle\"]\n";
  const fs::path file = sweep(planners);
  const RunRecordsTable table = read_run_records(file);
  ASSERT_EQ(table.cell_count(), 14u + 4u + 2u);
  ASSERT_EQ(table.metrics.size(), 3u);
  EXPECT_EQ(table.metrics[0].name, "calls");
  EXPECT_EQ(table.metrics[1].name, "draws");
  EXPECT_EQ(table.metrics[2].name, "steps_told");
  for (std::size_t c = 0; c < table.cell_count(); ++c) {
    const bool metered = c >= 14;
    const std::vector<double> draws = metered ? read_metric_column(file, c, "draws") : std::vector<double>{};
    for (std::size_t r = 0; r < table.runs; ++r) {
      const std::size_t row = c * table.runs + r;
      for (const RunMetricColumn& metric : table.metrics) {
        EXPECT_EQ(metric.present[row], metered ? 1 : 0) << metric.name << " cell " << c;
        EXPECT_EQ(std::isnan(metric.values[row]), !metered);
      }
      if (metered) {
        EXPECT_EQ(table.metrics[1].values[row], draws[r]);
        EXPECT_EQ(table.metrics[2].values[row], static_cast<double>(table.steps[row])); // steps_told is the steps
      }
    }
  }
}

TEST_F(RunRecordsTableTest, RefusesAResultsFileWithoutRecords) {
  const fs::path file = sweep(SmallInputs::kPlanners, RecordsMode::none);
  EXPECT_THAT(input_error_message([&] { read_run_records(file); }),
              HasSubstr(file.string() + ": records: the file has no per-run records (records \"none\")"));
  EXPECT_EQ(read_finished_results(file).records, "none"); // its summary can still be read
}

TEST_F(RunRecordsTableTest, RefusesAFileThatIsNotResults) {
  testing::write_text(inputs.dir / "notes.h5", "not HDF5 at all\n");
  EXPECT_THAT(input_error_message([&] { read_run_records(inputs.dir / "notes.h5"); }),
              HasSubstr(fs::path(inputs.dir / "notes.h5").string() + ":"));
  EXPECT_THAT(input_error_message([&] { read_run_records(inputs.dir / "dataset.h5"); }), HasSubstr("hazsim-results"));
}

} // namespace
} // namespace hazsim
