// Crash-safe, resumable sweeps: a sweep killed (SIGKILL) at named points and mid-block from
// outside, or stopped by SIGINT, resumes to results identical to an unbroken sweep's, cell by cell,
// run by run and byte for byte; resuming is refused for another scenario or hazsim; records
// "none" streams; no NaN reaches a result file.

#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/results/sweep_journal.hpp"

#include "sim_fixtures.hpp"
#include "sweep_resume_support.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <regex>
#include <spawn.h>
#include <sys/wait.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::run_hazsim;
using testing::SmallInputs;
using testing::write_text;
using testing::block_files;
using testing::expect_same_results;
using testing::kKilled;
using testing::resume_scenario;
using testing::sweep;
using testing::sweep_arguments;
using testing::BackgroundSweep;

struct ResumeFixture : ::testing::Test {
  SmallInputs inputs;
  fs::path scenario = inputs.write_scenario(resume_scenario(inputs));
  fs::path reference = inputs.dir / "reference";

  void SetUp() override { ASSERT_EQ(sweep(inputs, scenario, reference).exit_status, 0); }
};

using SweepResume = ResumeFixture;

TEST_F(SweepResume, AnUnbrokenSweepLeavesResultsAndNoJournal) {
  EXPECT_TRUE(fs::exists(reference / "results.h5"));
  EXPECT_FALSE(fs::exists(SweepJournal::directory_of(reference)));
  const ProcessResult again = sweep(inputs, scenario, reference, {"--resume"});
  EXPECT_EQ(again.exit_status, 2);
  EXPECT_THAT(again.standard_error, HasSubstr("nothing to resume in " + reference.string() +
                                              ": it holds no interrupted sweep (its results.h5 is from a finished one)"));
}

// Each named point in turn (HAZSIM_TEST_KILL_AT): the process SIGKILLs itself there, is resumed
// and ends identical to the unbroken sweep.
TEST_F(SweepResume, KilledAtEveryNamedPointResumesIdentically) {
  const std::vector<std::string> points{
      "block-temporary:0",  // early: the first block written but not renamed, nothing saved
      "block-committed:0",  // the first block saved
      "block-temporary:5",  // during a block write, between the temporary and the rename
      "block-committed:7",  // between blocks
      "block-committed:11", // the last block saved, results.h5 not yet written
      "results-temporary:0", // results.h5 written under its temporary name, not renamed
      "results-committed:0", // results.h5 and summaries in place, the journal not yet removed
  };
  for (const std::string& point : points) {
    SCOPED_TRACE(point);
    const fs::path out = inputs.dir / ("killed-" + std::regex_replace(point, std::regex(":"), "-"));
    EXPECT_EQ(sweep(inputs, scenario, out, {}, {"HAZSIM_TEST_KILL_AT=" + point}).exit_status, kKilled);
    EXPECT_EQ(fs::exists(out / "results.h5"), point == "results-committed:0");
    ASSERT_TRUE(SweepJournal::exists(out));
    const ProcessResult resumed = sweep(inputs, scenario, out, {"--resume"});
    ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
    expect_same_results(reference, out);
  }
}

// Under an evolving hazard: killed between blocks and during a block write, resumed on two threads,
// identical to the unbroken sweep.
TEST(SweepResumeUnderAnEvolvingHazard, KilledAndResumedIsTheUnbrokenSweep) {
  const SmallInputs inputs{SmallInputs::kEveryLevel};
  const fs::path scenario = inputs.write_scenario(resume_scenario(inputs, 600, SmallInputs::kClosingHazard));
  const fs::path reference = inputs.dir / "reference";
  ASSERT_EQ(sweep(inputs, scenario, reference).exit_status, 0);
  for (const std::string point : {"block-committed:4", "block-temporary:9"}) {
    SCOPED_TRACE(point);
    const fs::path out = inputs.dir / ("killed-" + std::regex_replace(point, std::regex(":"), "-"));
    EXPECT_EQ(sweep(inputs, scenario, out, {}, {"HAZSIM_TEST_KILL_AT=" + point}).exit_status, kKilled);
    const ProcessResult resumed = sweep(inputs, scenario, out, {"--resume", "--threads", "2"});
    ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
    expect_same_results(reference, out);
  }
}

// Killed, resumed, killed again in the resumed sweep, resumed again.
TEST_F(SweepResume, KilledTwiceResumesIdentically) {
  const fs::path out = inputs.dir / "twice";
  EXPECT_EQ(sweep(inputs, scenario, out, {}, {"HAZSIM_TEST_KILL_AT=block-temporary:3"}).exit_status, kKilled);
  EXPECT_EQ(block_files(out).size(), 3u);
  EXPECT_EQ(sweep(inputs, scenario, out, {"--resume"}, {"HAZSIM_TEST_KILL_AT=block-committed:8"}).exit_status, kKilled);
  EXPECT_EQ(block_files(out).size(), 9u);
  const ProcessResult resumed = sweep(inputs, scenario, out, {"--resume", "--quiet"});
  ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
  EXPECT_THAT(resumed.standard_output, HasSubstr("resumed at run 450"));
  expect_same_results(reference, out);
}

// A leftover temporary (a block write the kill interrupted) is removed on resume.
TEST_F(SweepResume, StrayTemporariesAreRemovedOnResume) {
  const fs::path out = inputs.dir / "stray";
  EXPECT_EQ(sweep(inputs, scenario, out, {}, {"HAZSIM_TEST_KILL_AT=block-committed:2"}).exit_status, kKilled);
  write_text(SweepJournal::directory_of(out) / "block-0000000000150.h5.tmp-1-0", "half a file");
  ASSERT_EQ(sweep(inputs, scenario, out, {"--resume"}).exit_status, 0);
  expect_same_results(reference, out);
}

// A SIGKILL from outside while a block is half simulated: one thread is held after run 130 (block
// 2 cannot be handed off), the other simulates on until the buffers are full. The journal then
// holds whole blocks only, and the resumed sweep is identical.
TEST_F(SweepResume, KilledFromOutsideMidBlockOnTwoThreadsResumesIdentically) {
  const fs::path out = inputs.dir / "mid-block";
  const fs::path paused = inputs.dir / "paused";
  {
    BackgroundSweep background(sweep_arguments(inputs, scenario, out, {"--threads", "2"}), inputs.dir / "err.txt", {},
                               testing::pause_at("run-simulated:130", paused));
    ASSERT_TRUE(testing::wait_until_paused(background, paused)) << read_file(inputs.dir / "err.txt");
    background.signal(SIGKILL);
    EXPECT_EQ(background.wait(), kKilled);
  }
  EXPECT_FALSE(fs::exists(out / "results.h5"));
  EXPECT_LE(block_files(out).size(), 2u) << "block 2 was never complete";
  const ProcessResult resumed = sweep(inputs, scenario, out, {"--resume", "--threads", "1"});
  ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
  expect_same_results(reference, out);
}

// SIGINT while block 1 is being saved (the journal's writer is held after its commit): the sweep
// stops after the block it was handing off (block 2: the writer takes one block at a time), says
// how far it got and how to resume, exits 130 and writes no results; the resumed sweep is
// identical.
TEST_F(SweepResume, InterruptedOnTwoThreadsStopsAfterTheCurrentBlockAndResumes) {
  const fs::path out = inputs.dir / "interrupted";
  const fs::path errors = inputs.dir / "sigint.txt";
  const fs::path paused = inputs.dir / "paused";
  {
    BackgroundSweep background(sweep_arguments(inputs, scenario, out, {"--threads", "2"}), errors, {},
                               testing::pause_at("block-committed:1", paused));
    ASSERT_TRUE(testing::wait_until_paused(background, paused)) << read_file(errors);
    background.signal(SIGINT);
    EXPECT_EQ(background.wait(), 130);
  }
  const std::string message = read_file(errors);
  EXPECT_THAT(message, HasSubstr("stopped by SIGINT after 150 of 600 runs")) << message;
  EXPECT_EQ(block_files(out).size(), 3u) << "every finished block, and only those, is saved";
  EXPECT_THAT(message, HasSubstr("to continue: cd "));
  EXPECT_THAT(message, HasSubstr(" --resume\n"));
  EXPECT_FALSE(fs::exists(out / "results.h5"));
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
  const ProcessResult resumed = sweep(inputs, scenario, out, {"--resume", "--threads", "2"});
  ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
  EXPECT_THAT(resumed.standard_output, HasSubstr("resumed at run 150"));
  expect_same_results(reference, out);
}

TEST_F(SweepResume, RefusedForAnotherScenarioVersionOrRecordsMode) {
  const fs::path out = inputs.dir / "refused";
  EXPECT_EQ(sweep(inputs, scenario, out, {}, {"HAZSIM_TEST_KILL_AT=block-committed:4"}).exit_status, kKilled);
  const auto expect_refusal = [&](const ProcessResult& result, const std::string& expected) {
    EXPECT_EQ(result.exit_status, 2) << result.standard_error;
    EXPECT_EQ(testing::line_count(result.standard_error), 1) << result.standard_error;
    EXPECT_THAT(result.standard_error, HasSubstr("hazsim: error: cannot resume the sweep in " + out.string() + ": "));
    EXPECT_THAT(result.standard_error, HasSubstr(expected));
    EXPECT_FALSE(fs::exists(out / "results.h5"));
  };
  std::string other = resume_scenario(inputs);
  other = std::regex_replace(other, std::regex("seed = 7"), "seed = 8");
  const fs::path other_scenario = inputs.write_scenario(other, "other.toml");
  expect_refusal(sweep(inputs, other_scenario, out, {"--resume"}), "it is a sweep of another scenario ('small' from ");
  expect_refusal(sweep(inputs, scenario, out, {"--resume", "--records", "none"}),
                 "it keeps records \"all\", not \"none\" (give the same --records)");
  expect_refusal(sweep(inputs, scenario, out, {"--resume", "--runs", "700"}), "it is a sweep of 600 runs, not 700");
  expect_refusal(sweep(inputs, scenario, out, {"--resume", "--block-runs", "60"}),
                 "it is written in blocks of 50 runs, not 60");

  // Another hazsim: the journal is edited to look as if an older version had started it.
  const fs::path header = SweepJournal::directory_of(out) / "journal.json";
  const std::string original = read_file(header);
  write_text(header, std::regex_replace(original, std::regex(R"("hazsim_version": "[^"]*")"),
                                        R"("hazsim_version": "0.0.1-old")"));
  expect_refusal(sweep(inputs, scenario, out, {"--resume"}), "it was started by hazsim 0.0.1-old (revision ");
  write_text(header, original);

  // Without --resume the interrupted sweep is not overwritten; --restart discards it.
  const ProcessResult fresh = sweep(inputs, scenario, out);
  EXPECT_EQ(fresh.exit_status, 2);
  EXPECT_THAT(fresh.standard_error, HasSubstr(out.string() + " holds an interrupted sweep of 'small' (600 runs): "
                                              "continue it with --resume, or discard it with --restart"));
  ASSERT_EQ(sweep(inputs, other_scenario, out, {"--restart"}).exit_status, 0);
  EXPECT_FALSE(fs::exists(SweepJournal::directory_of(out)));
  ASSERT_EQ(sweep(inputs, scenario, out).exit_status, 0);
  expect_same_results(reference, out);
}

// Records "none": per-cell results only (identical to the full sweep's), at most one block file
// in the journal, and resuming works.
TEST_F(SweepResume, WithoutRecordsStreamsAndResumes) {
  const fs::path unbroken = inputs.dir / "none-reference";
  ASSERT_EQ(sweep(inputs, scenario, unbroken, {"--records", "none"}).exit_status, 0);
  const h5::Node full = h5::Node::open_file(reference / "results.h5");
  const h5::Node cells_only = h5::Node::open_file(unbroken / "results.h5");
  EXPECT_FALSE(cells_only.has("runs"));
  EXPECT_EQ(cells_only.string_attribute("records"), "none");
  EXPECT_EQ(full.string_attribute("records"), "all");
  for (const char* name : {"successes", "both", "only_cell"}) {
    EXPECT_EQ(full.group("cells").read<std::uint64_t>(name), cells_only.group("cells").read<std::uint64_t>(name));
  }
  EXPECT_EQ(full.group("cells").read<double>("mean_time"), cells_only.group("cells").read<double>("mean_time"));
  EXPECT_EQ(read_file(reference / "summary.csv"), read_file(unbroken / "summary.csv"));

  for (const std::string point : {"block-committed:6", "block-temporary:9"}) {
    SCOPED_TRACE(point);
    const fs::path out = inputs.dir / ("none-" + point.substr(6, 3));
    EXPECT_EQ(sweep(inputs, scenario, out, {"--records", "none"}, {"HAZSIM_TEST_KILL_AT=" + point}).exit_status, kKilled);
    EXPECT_EQ(block_files(out).size(), 1u) << "only the latest checkpoint is kept";
    ASSERT_EQ(sweep(inputs, scenario, out, {"--records", "none", "--resume"}).exit_status, 0);
    expect_same_results(unbroken, out);
  }
}

// The scenario key does the same as --records, and is checked.
TEST(SweepRecords, ScenarioKeyIsReadAndChecked) {
  SmallInputs inputs;
  const fs::path out = inputs.dir / "out";
  const fs::path scenario = inputs.write_scenario(resume_scenario(inputs, 100, "records = \"none\""));
  ASSERT_EQ(sweep(inputs, scenario, out).exit_status, 0);
  EXPECT_FALSE(h5::Node::open_file(out / "results.h5").has("runs"));
  const ProcessResult bad = sweep(inputs, inputs.write_scenario(resume_scenario(inputs, 100, "records = \"some\""), "bad.toml"), out);
  EXPECT_EQ(bad.exit_status, 2);
  EXPECT_THAT(bad.standard_error, HasSubstr("bad.toml: line 6 (records): must be \"all\" or \"none\", not \"some\""));
}

// A billion runs are accepted (64-bit run counters; streams keyed by the 64-bit run number).
TEST(SweepRecords, ABillionRunsAreAccepted) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const Scenario scenario = load_scenario(inputs.write_scenario(resume_scenario(inputs, 1'000'000'000)), registry);
  EXPECT_EQ(scenario.runs, 1'000'000'000u);
  EXPECT_EQ(sweep_block_runs(scenario.runs, 0), 1u << 15) << "blocks stay small however many runs";
}

// In the library: a sweep resumed from the totals of an earlier one's block equals the unbroken sweep.
TEST(SweepResumeEngine, ResumedFromTotalsEqualsUnbrokenOnTwoThreads) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(resume_scenario(inputs, 300)), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  struct KeepAt final : SweepSink {
    std::uint64_t at = 0;
    std::vector<CellTotals> totals;
    void write_block(const RunBlock& block) override {
      if (block.first_run + block.runs == at) {
        totals.assign(block.totals.begin(), block.totals.end());
      }
    }
  } keep;
  keep.at = 150;
  const SweepOutcome unbroken = run_sweep(experiment, registry, [&] {
    SweepOptions options;
    options.block_runs = 30;
    options.sink = &keep;
    return options;
  }());
  SweepOptions resumed_options;
  resumed_options.block_runs = 30;
  resumed_options.first_run = 150;
  resumed_options.initial_totals = keep.totals;
  const SweepOutcome resumed = run_sweep(experiment, registry, resumed_options);
  ASSERT_EQ(resumed.totals.size(), unbroken.totals.size());
  for (std::size_t c = 0; c < unbroken.totals.size(); ++c) {
    EXPECT_EQ(resumed.totals[c].successes, unbroken.totals[c].successes);
    EXPECT_EQ(resumed.totals[c].steps, unbroken.totals[c].steps);
    EXPECT_EQ(resumed.totals[c].time, unbroken.totals[c].time); // exact sums: every digit
    EXPECT_EQ(resumed.totals[c].path_length, unbroken.totals[c].path_length);
    EXPECT_EQ(resumed.totals[c].versus_baseline.only_cell, unbroken.totals[c].versus_baseline.only_cell);
  }
  EXPECT_EQ(resumed.missions_simulated, 150 * unbroken.totals.size());
  EXPECT_EQ(resumed.runs_done, 300u);
}

// A stop request is honoured between blocks.
TEST(SweepResumeEngine, StopRequestEndsAfterTheCurrentBlock) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(resume_scenario(inputs, 300)), inputs.files, registry);
  std::atomic<bool> stop{true};
  SweepOptions options;
  options.block_runs = 30;
  options.stop_requested = &stop;
  const SweepOutcome outcome = run_sweep(*loaded->experiment, registry, options);
  EXPECT_TRUE(outcome.interrupted);
  EXPECT_EQ(outcome.runs_done, 30u);
  EXPECT_EQ(outcome.totals[0].runs, 30u);
}

// The write-time guard: a record with NaN time or infinite length is refused, and nothing is written.
TEST(ResultGuard, NonFiniteRecordsAndCellsAreNeverWritten) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(resume_scenario(inputs, 2)), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  const std::size_t cells = experiment.cells().size();
  std::vector<MissionRecord> records(2 * cells);
  records[cells + 1].time = std::nan("");
  const std::vector<VertexIndex> starts{0, 0};
  const std::vector<CellTotals> totals(cells);
  const RunBlock block{0, 2, cells, records, starts, totals, {}, totals};
  {
    ResultsWriter writer(inputs.dir / "out" / "results.h5", experiment);
    try {
      writer.write_block(block);
      ADD_FAILURE() << "a NaN record was written";
    } catch (const NonFiniteResult& error) {
      EXPECT_THAT(error.what(), HasSubstr("results.h5: time of run 1, cell " + experiment.cell_name(1) +
                                          ": non-finite value nan (not written)"));
    }
  }
  EXPECT_FALSE(fs::exists(inputs.dir / "out" / "results.h5"));

  {
    SweepJournal journal = SweepJournal::create(inputs.dir / "journal", journal_header(experiment, 2), experiment);
    records[cells + 1].time = 1;
    records[3].path_length = INFINITY;
    EXPECT_THROW(journal.write_block(block), NonFiniteResult);
    EXPECT_TRUE(block_files(inputs.dir / "journal").empty());
  }

  SweepOutcome outcome;
  outcome.totals.assign(cells, CellTotals{});
  outcome.totals[2].runs = 2;
  outcome.totals[2].time.add(-INFINITY); // a sum that is no number
  std::vector<CellSummary> summary = summarise_cells(experiment, outcome);
  EXPECT_THROW(require_finite_cells(experiment, summary, "summary.csv"), NonFiniteResult);
  summary = summarise_cells(experiment, SweepOutcome{std::vector<CellTotals>(cells)});
  summary[0].versus_baseline.mcnemar_p = std::nan("");
  EXPECT_THROW(require_finite_cells(experiment, summary, "summary.csv"), NonFiniteResult);
}

} // namespace
} // namespace hazsim
