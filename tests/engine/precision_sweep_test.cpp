// A sweep with a precision target (engine/cell_stopping.hpp, docs/semantics.md §6.4): each cell
// stops once its anytime-valid interval is within the target on each side, decided after every
// block from the totals alone. So the runs, the records and the decisions are the same on any
// thread count, block after block, and after a resume; a stopped cell's later runs are skipped
// (never simulated); and every cell either met the target or ran to the cap.

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/engine/cell_stopping.hpp"
#include "hazsim/engine/sweep.hpp"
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

constexpr double kTarget = 0.12;
constexpr std::uint64_t kBlock = 20;

class PrecisionSweepTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::unique_ptr<LoadedExperiment> load(const std::string& keys = "precision = 0.12") {
    return load_experiment(inputs.write_scenario(inputs.scenario_text(SmallInputs::kPlanners, keys)), inputs.files,
                           registry);
  }

  using Swept = testing::RecordedSweep;
  Swept sweep(const Experiment& experiment, int threads, std::uint64_t first_run = 0,
              std::vector<CellTotals> totals = {}) {
    return testing::recorded_sweep(experiment, registry, threads, kBlock, first_run, std::move(totals));
  }

};

TEST_F(PrecisionSweepTest, EveryCellStopsAtABlockEndOnceItsIntervalIsWithinTheTarget) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  const std::uint64_t cap = sequence_runs_for(kTarget);
  ASSERT_EQ(experiment.scenario().runs, cap); // the runs are the target's cap
  const Swept swept = sweep(experiment, 2);
  const std::size_t cells = experiment.cells().size();
  std::uint64_t simulated = 0, stopped_early = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const CellTotals& total = swept.outcome.totals[c];
    simulated += total.runs;
    // Its runs are a prefix, a whole number of blocks unless it ran to the cap…
    for (std::uint64_t r = 0; r < cap; ++r) {
      EXPECT_EQ(swept.records[r * cells + c].skipped(), r >= total.runs) << experiment.cell_name(c) << " run " << r;
    }
    if (total.runs == cap) { // the cap is where every count meets the target
      EXPECT_LE(sequence_half_width(total.successes, total.runs), kTarget) << experiment.cell_name(c);
      continue;
    }
    ++stopped_early;
    EXPECT_EQ(total.runs % kBlock, 0u) << experiment.cell_name(c);
    // …it stopped because the target was met then, and not one block sooner.
    EXPECT_LE(sequence_half_width(total.successes, total.runs), kTarget) << experiment.cell_name(c);
    std::uint64_t earlier = 0;
    for (std::uint64_t r = 0; r + kBlock < total.runs; ++r) {
      earlier += swept.records[r * cells + c].success() ? 1 : 0;
    }
    EXPECT_GT(sequence_half_width(earlier, total.runs - kBlock), kTarget) << experiment.cell_name(c);
  }
  EXPECT_GT(stopped_early, 0u); // the scenario's cells are not all at a rate near ½
  EXPECT_EQ(swept.outcome.missions_simulated, simulated); // skipped runs cost no mission
  EXPECT_LT(simulated, cap * cells);
}

TEST_F(PrecisionSweepTest, TheSameRunsAndRecordsOnAnyThreadCountAndAfterAResume) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  const Swept one = sweep(experiment, 1), two = sweep(experiment, 2);
  EXPECT_EQ(one.records, two.records);
  const std::size_t cells = experiment.cells().size();
  // Resumed after 4 blocks from the totals a journal keeps: the unbroken sweep's records.
  const std::vector<CellTotals> totals = testing::totals_after(experiment, one, 4 * kBlock);
  const Swept resumed = sweep(experiment, 2, 4 * kBlock, totals);
  ASSERT_EQ(resumed.records.size(), one.records.size() - 4 * kBlock * cells);
  EXPECT_TRUE(std::equal(resumed.records.begin(), resumed.records.end(), one.records.begin() + 4 * kBlock * cells));
  for (std::size_t c = 0; c < cells; ++c) {
    EXPECT_EQ(resumed.outcome.totals[c].runs, one.outcome.totals[c].runs);
    EXPECT_EQ(resumed.outcome.totals[c].successes, one.outcome.totals[c].successes);
  }
}

TEST_F(PrecisionSweepTest, WithoutATargetEveryCellRunsEveryRun) {
  const auto loaded = load("");
  CellTotals precise;
  precise.runs = 1'000'000; // any interval is narrow after a million runs
  const std::vector<CellTotals> totals(loaded->experiment->cells().size(), precise);
  const std::vector<std::uint8_t> running = cells_still_running(*loaded->experiment, totals);
  EXPECT_EQ(std::count(running.begin(), running.end(), 1), static_cast<std::ptrdiff_t>(running.size()));
}

TEST_F(PrecisionSweepTest, TargetsAndCapsAreChecked) {
  const auto capped = load("precision = 0.12\nmax_runs = 50");
  EXPECT_EQ(capped->experiment->scenario().runs, 50u);
  const auto error = [&](const std::string& keys) {
    try {
      load(keys);
    } catch (const InputError& failure) {
      return std::string(failure.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("precision = 0.5"), HasSubstr("(precision): a half-width must lie in (0, 0.5), e.g. 0.02"));
  EXPECT_THAT(error("precision = 0"), HasSubstr("(precision): a half-width must lie in (0, 0.5)"));
  EXPECT_THAT(error("max_runs = 50"), HasSubstr("(max_runs): caps a precision target's runs: give precision too"));
  const Scenario scenario = load_scenario(inputs.write_scenario(inputs.scenario_text()), registry);
  EXPECT_THROW(load_experiment(scenario, inputs.files, {.runs = 10, .precision = 0.1}), UsageError);
  EXPECT_THROW(load_experiment(scenario, inputs.files, {.max_runs = 10}), UsageError);
  EXPECT_EQ(load_experiment(scenario, inputs.files, {.precision = 0.1, .max_runs = 60})->experiment->scenario().runs,
            60u);
}

} // namespace
} // namespace hazsim
