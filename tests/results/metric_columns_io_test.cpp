// The planners' metric columns in results.h5 and in the journal's blocks: written per cell and
// run, read back by name, absent for planners without metrics, and malformed columns refused.

#include "hazsim/results/metric_columns_io.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/results/sweep_journal.hpp"
#include "hazsim/results/sweep_summary.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "metered_planner.hpp"
#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::input_error_message;
using testing::SmallInputs;
namespace fs = std::filesystem;

class MetricColumns : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = testing::builtins_and_metered();

  std::unique_ptr<LoadedExperiment> load(const std::string& planners, std::uint64_t runs = 100) {
    return load_experiment(inputs.write_scenario(inputs.scenario_text(planners)), inputs.files, registry, {.runs = runs});
  }

  // The sweep's results.h5, written in blocks of 30 runs.
  fs::path write_results(const Experiment& experiment, const std::string& name) {
    const fs::path file = inputs.dir / name / "results.h5";
    ResultsWriter writer(file, experiment);
    SweepOptions options;
    options.sink = &writer;
    options.block_runs = 30;
    writer.finish(summarise_cells(experiment, run_sweep(experiment, registry, options)));
    return file;
  }
};

TEST_F(MetricColumns, AreWrittenPerCellAndReadBackByName) {
  const auto loaded = load(std::string(SmallInputs::kPlanners) + testing::kMeteredPlanner);
  const Experiment& experiment = *loaded->experiment;
  const fs::path file = write_results(experiment, "out");
  for (std::size_t cell = 14; cell < 18; ++cell) {
    const std::vector<double> calls = read_metric_column(file, cell, "calls");
    const std::vector<double> draws = read_metric_column(file, cell, "draws");
    ASSERT_EQ(calls.size(), 100u);
    ASSERT_EQ(draws.size(), 100u);
    for (std::uint64_t run : {0u, 29u, 30u, 77u, 99u}) { // across block ends
      std::vector<double> replayed;
      const MissionRecord record = replay_mission(experiment, registry, cell, run, nullptr, &replayed);
      EXPECT_EQ(calls[run], record.replans);
      EXPECT_EQ(draws[run], replayed[1]) << "cell " << cell << ", run " << run; // exact
      EXPECT_EQ(read_metric_column(file, cell, "steps_told")[run], record.steps);
    }
  }
  const h5::Node runs = h5::Node::open_file(file).group("runs");
  const h5::Node group = runs.group("metrics").group("15");
  EXPECT_EQ(group.string_attribute("planner"), "metered");
  EXPECT_EQ(group.string_attribute("names"), "calls,draws,steps_told");
  EXPECT_FALSE(runs.group("metrics").has("0")) << "cells whose planner declares no metrics have no group";
  EXPECT_EQ(runs.group("metrics").shape("15/draws"), (std::vector<hsize_t>{100}));

  EXPECT_THAT(input_error_message([&] { read_metric_column(file, 15, "replans"); }),
              HasSubstr("/runs/metrics/15/replans: cell 15 (planner 'metered') has no metric 'replans' (its metrics: "
                        "calls,draws,steps_told)"));
  EXPECT_THAT(input_error_message([&] { read_metric_column(file, 0, "calls"); }),
              HasSubstr("cell 0 (planner 'risk-aware') has no metrics: its planner declares none"));
  EXPECT_THAT(input_error_message([&] { read_metric_column(file, 18, "calls"); }), HasSubstr("has 18 cells, no cell 18"));
}

TEST_F(MetricColumns, PlannersWithoutMetricsWriteNoMetricsGroup) {
  const auto loaded = load(SmallInputs::kPlanners);
  const fs::path file = write_results(*loaded->experiment, "plain");
  EXPECT_FALSE(h5::Node::open_file(file).group("runs").has("metrics"));
  EXPECT_THAT(input_error_message([&] { read_metric_column(file, 0, "calls"); }), HasSubstr("has no metrics"));
}

TEST_F(MetricColumns, WithoutRecordsThereAreNone) {
  const auto loaded =
      load_experiment(inputs.write_scenario(inputs.scenario_text(testing::kMeteredPlanner, "records = \"none\"")),
                      inputs.files, registry, {.runs = 50});
  const fs::path file = write_results(*loaded->experiment, "none");
  EXPECT_FALSE(h5::Node::open_file(file).has("runs"));
  EXPECT_THAT(input_error_message([&] { read_metric_column(file, 0, "calls"); }), HasSubstr("holds no runs (records \"none\")"));
}

// The write-time guard covers the metrics too (the mission refuses them first: planner_metrics_test).
TEST_F(MetricColumns, ANonFiniteMetricIsNeverWritten) {
  const auto loaded = load(testing::kMeteredPlanner, 2);
  const Experiment& experiment = *loaded->experiment;
  const std::size_t cells = experiment.cells().size();
  const std::vector<MissionRecord> records(2 * cells);
  const std::vector<VertexIndex> starts{0, 0};
  const std::vector<CellTotals> totals(cells);
  std::vector<double> metrics(2 * cells * 3, 1.0);
  metrics[3 * cells + 3 * 2 + 1] = INFINITY; // run 1, cell 2, draws
  {
    ResultsWriter writer(inputs.dir / "guarded" / "results.h5", experiment);
    try {
      writer.write_block(RunBlock{0, 2, cells, records, starts, totals, metrics});
      ADD_FAILURE() << "an infinite metric was written";
    } catch (const NonFiniteResult& error) {
      EXPECT_THAT(error.what(), HasSubstr("metric 'draws' of run 1, cell " + experiment.cell_name(2) +
                                          ": non-finite value inf (not written)"));
    }
  }
  EXPECT_FALSE(fs::exists(inputs.dir / "guarded" / "results.h5"));
}

// A results.h5 whose cell 0 has the metric `m` as `make(group)` writes it.
template <class Make> fs::path hand_made_results(const fs::path& file, Make make) {
  const h5::Node root = h5::Node::create_file(file);
  h5::stamp_layout(root, kResultsFiletype, kResultsVersion);
  root.set_attribute("records", "all");
  root.set_attribute("runs", std::int64_t{3});
  root.create_group("cells").write_strings("planner", {"p"});
  const h5::Node group = root.create_group("runs").create_group("metrics").create_group("0");
  group.set_attribute("names", "m");
  make(group);
  return file;
}

TEST_F(MetricColumns, AMalformedColumnIsAnInputError) {
  const fs::path short_column = hand_made_results(inputs.dir / "short.h5", [](const h5::Node& group) {
    group.write("m", std::vector<double>{1, 2});
  });
  EXPECT_THAT(input_error_message([&] { read_metric_column(short_column, 0, "m"); }),
              HasSubstr("short.h5: /runs/metrics/0/m: shape [2], expected [3]"));
  const fs::path not_finite = hand_made_results(inputs.dir / "nan.h5", [](const h5::Node& group) {
    group.write("m", std::vector<double>{1, std::nan(""), 3});
  });
  EXPECT_THAT(input_error_message([&] { read_metric_column(not_finite, 0, "m"); }), HasSubstr("run 1: nan is not a finite number"));
  const fs::path text = hand_made_results(inputs.dir / "text.h5", [](const h5::Node& group) {
    group.write_strings("m", {"a", "b", "c"});
  });
  EXPECT_THAT(input_error_message([&] { read_metric_column(text, 0, "m"); }), HasSubstr("text.h5: /runs/metrics/0/m"));
  const fs::path group_instead = hand_made_results(inputs.dir / "group.h5", [](const h5::Node& group) {
    group.create_group("m");
  });
  EXPECT_THAT(input_error_message([&] { read_metric_column(group_instead, 0, "m"); }), HasSubstr("group.h5: /runs/metrics/0/m"));
}

// A journal block without the columns the experiment's planners declare cannot be resumed.
TEST_F(MetricColumns, AJournalBlockWithoutTheColumnsIsAnInputError) {
  PlannerRegistry unmetered = PlannerRegistry::with_builtins();
  unmetered.add("metered", "the same walk, registered without metrics", {},
                [](const PlannerParameters&) { return std::make_unique<testing::MeteredPlanner>(); });
  const fs::path scenario = inputs.write_scenario(inputs.scenario_text(testing::kMeteredPlanner));
  const auto without = load_experiment(scenario, inputs.files, unmetered, {.runs = 20});
  const auto with = load_experiment(scenario, inputs.files, registry, {.runs = 20});
  const fs::path out = inputs.dir / "journal";
  {
    SweepJournal journal = SweepJournal::create(out, journal_header(*without->experiment, 10), *without->experiment);
    SweepOptions options;
    options.sink = &journal;
    options.block_runs = 10;
    run_sweep(*without->experiment, unmetered, options);
  }
  EXPECT_THAT(input_error_message([&] { SweepJournal::open(out, *with->experiment); }),
              HasSubstr("block-0000000000000.h5: /runs/metrics: missing group"));
  const SweepJournal reopened = SweepJournal::open(out, *without->experiment);
  EXPECT_EQ(reopened.runs_done(), 20u);
}

} // namespace
} // namespace hazsim
