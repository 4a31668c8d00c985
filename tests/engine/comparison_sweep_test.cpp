// A sweep with sequential comparisons (the key `compare`; engine/cell_stopping.hpp, docs/semantics.md
// §6.5): the two cells of a comparison run, over the same runs, until the anytime-valid interval
// of their paired difference excludes 0 (or, with a precision target, is within it); a cell in no
// comparison and with no precision target runs every run. Decided after every block from the
// totals alone: the same runs on any thread count and after a resume.

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/engine/cell_stopping.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/results/comparison_summary.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "recorded_sweep.hpp"
#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

constexpr std::uint64_t kBlock = 20;
constexpr const char* kPlanners = R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
)";
constexpr const char* kCompared = R"(runs = 600
compare = ["risk-aware/oracle=shortest-path/no-sensor", "risk-aware/vision=risk-aware/no-sensor"]
)";

class ComparisonSweepTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  // The fire grid (sim_fixtures.hpp), where planners differ, with `keys` in place of its `runs = 150`.
  std::unique_ptr<LoadedExperiment> load(const std::string& keys = kCompared, const ScenarioOverrides& overrides = {}) {
    std::string text = testing::fire_grid_scenario(inputs, kPlanners);
    const bool has_runs = keys.find("runs = ") != std::string::npos;
    text.replace(text.find("runs = 150\n"), 11, has_runs ? keys : "runs = 150\n" + keys + "\n");
    return load_experiment(load_scenario(inputs.write_scenario(text), registry), inputs.files, overrides);
  }

  std::string error(const std::string& keys, const ScenarioOverrides& overrides = {}) {
    try {
      load(keys, overrides);
    } catch (const std::exception& failure) {
      return failure.what();
    }
    return "no error";
  }

  using Swept = testing::RecordedSweep;
  Swept sweep(const Experiment& experiment, int threads, std::uint64_t first_run = 0,
              std::vector<CellTotals> totals = {}) {
    return testing::recorded_sweep(experiment, registry, threads, kBlock, first_run, std::move(totals));
  }

  // The paired counts of cells a and b over the first `runs` runs both simulated.
  static PairedCounts paired(const Swept& swept, std::size_t cells, std::size_t a, std::size_t b, std::uint64_t runs) {
    PairedCounts counts;
    for (std::uint64_t r = 0; r < runs; ++r) {
      const MissionRecord &first = swept.records[r * cells + a], &second = swept.records[r * cells + b];
      if (!first.skipped() && !second.skipped()) {
        counts.add(first.success(), second.success());
      }
    }
    return counts;
  }

};

TEST_F(ComparisonSweepTest, EachEntryComparesItsCellsAtEveryTau) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  ASSERT_EQ(experiment.comparisons().size(), 6u); // two entries × three τ
  for (const CellComparison& comparison : experiment.comparisons()) {
    EXPECT_FALSE(comparison.with_baseline);
    EXPECT_EQ(experiment.cells()[comparison.cell].tau, experiment.cells()[comparison.against].tau);
    EXPECT_EQ(experiment.compared_cell(comparison.cell), comparison.against);
  }
  EXPECT_EQ(experiment.cell_name(experiment.comparisons()[0].cell), "risk-aware/oracle/τ=2");
  EXPECT_EQ(experiment.cell_name(experiment.comparisons()[1].cell), "risk-aware/oracle/τ=3");
  EXPECT_EQ(experiment.cell_name(experiment.comparisons()[0].against), "shortest-path/no-sensor/τ=2");
  // "baseline": every cell but the baseline's own against it, counted in versus_baseline.
  const auto with_baseline = load("compare = [\"baseline\"]");
  EXPECT_EQ(with_baseline->experiment->comparisons().size(), with_baseline->experiment->cells().size() - 3);
  for (const CellComparison& comparison : with_baseline->experiment->comparisons()) {
    EXPECT_TRUE(comparison.with_baseline);
    EXPECT_EQ(with_baseline->experiment->baseline_cell(comparison.cell), comparison.against);
  }
}

TEST_F(ComparisonSweepTest, ACellStopsWhenItsComparisonsAreDecidedAndNotOneBlockSooner) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  const std::size_t cells = experiment.cells().size();
  const Swept swept = sweep(experiment, 2);
  std::vector<std::uint8_t> compared(cells, 0);
  std::uint64_t decided_early = 0;
  for (const CellComparison& comparison : experiment.comparisons()) {
    compared[comparison.cell] = compared[comparison.against] = 1;
    const CellTotals &a = swept.outcome.totals[comparison.cell], &b = swept.outcome.totals[comparison.against];
    // Only these two comparisons: the two cells ran the same runs, every one of them paired.
    ASSERT_EQ(a.runs, b.runs) << experiment.cell_name(comparison.cell);
    const PairedCounts& counts = comparison_counts(comparison, swept.outcome.totals);
    EXPECT_EQ(counts.total(), a.runs);
    EXPECT_EQ(counts.both, paired(swept, cells, comparison.cell, comparison.against, a.runs).both);
    EXPECT_EQ(counts.only_cell, paired(swept, cells, comparison.cell, comparison.against, a.runs).only_cell);
    const ComparisonDecision decision = comparison_decision(counts, std::nullopt);
    if (a.runs == experiment.scenario().runs) {
      continue; // ran to the cap, decided or not
    }
    ++decided_early;
    EXPECT_EQ(a.runs % kBlock, 0u);
    EXPECT_NE(decision, ComparisonDecision::open) << experiment.cell_name(comparison.cell);
    EXPECT_EQ(comparison_decision(paired(swept, cells, comparison.cell, comparison.against, a.runs - kBlock), std::nullopt),
              ComparisonDecision::open)
        << experiment.cell_name(comparison.cell) << " was decided a block sooner";
  }
  // The oracle, which knows every danger, escapes the fire more often than the blind shortest
  // path, and that is known long before the cap.
  EXPECT_GT(decided_early, 0u);
  std::uint64_t simulated = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    simulated += swept.outcome.totals[c].runs;
    if (!compared[c]) { // no target of its own: every run
      EXPECT_EQ(swept.outcome.totals[c].runs, experiment.scenario().runs) << experiment.cell_name(c);
    }
  }
  EXPECT_EQ(swept.outcome.missions_simulated, simulated);
}

TEST_F(ComparisonSweepTest, TheSameRunsOnAnyThreadCountAndAfterAResume) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  const Swept one = sweep(experiment, 1), two = sweep(experiment, 2);
  ASSERT_EQ(one.records, two.records);
  const std::size_t cells = experiment.cells().size();
  // Resumed after 3 blocks from the totals a journal keeps, the compared counts among them.
  const std::vector<CellTotals> totals = testing::totals_after(experiment, one, 3 * kBlock);
  const Swept resumed = sweep(experiment, 2, 3 * kBlock, totals);
  ASSERT_EQ(resumed.records.size(), one.records.size() - 3 * kBlock * cells);
  EXPECT_TRUE(std::equal(resumed.records.begin(), resumed.records.end(), one.records.begin() + 3 * kBlock * cells));
}

TEST_F(ComparisonSweepTest, WithAPrecisionTargetACellMeetsItAndItsComparisons) {
  const auto loaded = load("precision = 0.15\ncompare = [\"risk-aware/oracle=shortest-path/no-sensor\"]\n");
  const Experiment& experiment = *loaded->experiment;
  const Swept swept = sweep(experiment, 2);
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const CellTotals& total = swept.outcome.totals[c];
    if (total.runs < experiment.scenario().runs) {
      EXPECT_LE(sequence_half_width(total.successes, total.runs), 0.15) << experiment.cell_name(c);
    }
  }
  for (const CellComparison& comparison : experiment.comparisons()) {
    if (swept.outcome.totals[comparison.cell].runs < experiment.scenario().runs) {
      EXPECT_NE(comparison_decision(comparison_counts(comparison, swept.outcome.totals), 0.15),
                ComparisonDecision::open);
    }
  }
  // The summary's rows are those decisions, with the interval of each difference.
  std::vector<CellSummary> summaries = summarise_cells(experiment, swept.outcome);
  const std::vector<ComparisonSummary> rows = summarise_comparisons(experiment, summaries);
  ASSERT_EQ(rows.size(), 3u); // one per τ
  EXPECT_EQ(rows[0].cell, "risk-aware/oracle");
  EXPECT_EQ(rows[0].against, "shortest-path/no-sensor");
  EXPECT_LE(rows[0].sequence.low, rows[0].difference);
  EXPECT_GE(rows[0].sequence.high, rows[0].difference);
}

TEST_F(ComparisonSweepTest, AComparisonDecidesFromItsIntervalAlone) {
  // 60 runs in which only the cell succeeded, 40 ties: the difference is clearly above 0.
  EXPECT_EQ(comparison_decision(PairedCounts{20, 60, 0, 20}, std::nullopt), ComparisonDecision::higher);
  EXPECT_EQ(comparison_decision(PairedCounts{20, 0, 60, 20}, std::nullopt), ComparisonDecision::lower);
  // A tie in every run: 0 stays inside, and is within a target once the runs are many.
  EXPECT_EQ(comparison_decision(PairedCounts{10, 0, 0, 10}, std::nullopt), ComparisonDecision::open);
  EXPECT_EQ(comparison_decision(PairedCounts{500, 0, 0, 500}, 0.02), ComparisonDecision::within);
  EXPECT_EQ(comparison_decision(PairedCounts{}, 0.02), ComparisonDecision::open);
}

TEST_F(ComparisonSweepTest, EntriesAreChecked) {
  EXPECT_THAT(error("compare = [\"risk-aware\"]"), HasSubstr("(compare[0]): 'risk-aware' is no comparison: write A=B"));
  EXPECT_THAT(error("compare = [\"risk-aware=cautious\"]"), HasSubstr("(compare[0]): 'risk-aware=cautious': no "
                                                                       "planner is labelled 'cautious'"));
  EXPECT_THAT(error("compare = [\"risk-aware/vision=risk-aware/vision\"]"),
              HasSubstr("compares risk-aware/vision with itself"));
  EXPECT_THAT(error("compare = [\"risk-aware/lidar=shortest-path\"]"),
              HasSubstr("planner 'risk-aware' runs no modality 'lidar'"));
  EXPECT_THAT(error("compare = [\"risk-aware/vision=shortest-path\", \"risk-aware/vision=risk-aware/oracle\"]"),
              HasSubstr("(compare[1]): 'risk-aware/vision=risk-aware/oracle': risk-aware/vision is already compared "
                        "with shortest-path/no-sensor"));
  EXPECT_THAT(error("baseline = \"\"\ncompare = [\"baseline\"]"),
              HasSubstr("compare \"baseline\" compares every cell with the baseline, and no baseline is named"));
  EXPECT_THAT(error("", {.comparisons = std::vector<std::string>{"shortest-path=nobody"}}),
              HasSubstr("--compare 'shortest-path=nobody': no planner is labelled 'nobody'"));
  EXPECT_THAT(error("compare = [\"baseline\"]", {.baseline = ""}),
              HasSubstr("and no baseline is named"));
}

} // namespace
} // namespace hazsim
