// distributed/block_scheduler.hpp and block_simulation.hpp: blocks simulated apart and handed back
// in any order give the sink, the totals and the outcome of one process's sweep exactly.

#include "hazsim/distributed/block_scheduler.hpp"
#include "hazsim/distributed/block_simulation.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sweep_resume_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace hazsim::testing {
namespace {

// Every block a sink is handed, copied.
struct RecordingSink final : SweepSink {
  std::vector<OwnedRunBlock> blocks;
  void write_block(const RunBlock& block) override { blocks.push_back(OwnedRunBlock::copy_of(block)); }
};

void expect_same_totals(const std::vector<CellTotals>& a, const std::vector<CellTotals>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c) {
    EXPECT_TRUE(a[c] == b[c]) << "cell " << c; // every count, and the exact sums' every digit
  }
}

// What the sink is handed: the blocks' runs and totals, cumulative and their own. Their records
// stay with whoever simulated them (written to the journal's shard).
void expect_same_blocks(const std::vector<OwnedRunBlock>& a, const std::vector<OwnedRunBlock>& handed_off) {
  ASSERT_EQ(a.size(), handed_off.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("block " + std::to_string(i));
    EXPECT_EQ(a[i].first_run, handed_off[i].first_run);
    EXPECT_EQ(a[i].runs, handed_off[i].runs);
    EXPECT_TRUE(handed_off[i].records_elsewhere);
    EXPECT_TRUE(handed_off[i].records.empty());
    expect_same_totals(a[i].totals, handed_off[i].totals);
    expect_same_totals(a[i].block_totals, handed_off[i].block_totals);
  }
}

class BlockSchedulerTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded =
      load_experiment(inputs.write_scenario(resume_scenario(inputs, 300)), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;

  // The sweep in blocks of 30 runs, handing its blocks to `sink` (none when null).
  static SweepOptions in_blocks_of_30(SweepSink* sink = nullptr) {
    SweepOptions options;
    options.block_runs = 30;
    options.sink = sink;
    return options;
  }

  // The unbroken sweep in blocks of 30, as one process runs it.
  RecordingSink unbroken_blocks;
  SweepOutcome unbroken = run_sweep(experiment, registry, in_blocks_of_30(&unbroken_blocks));

  // What a rank tells rank 0 of a block (with records "none": no shard).
  FinishedBlock simulated(const BlockRange& range) {
    return *simulate_and_keep_block(experiment, registry, range, {}, {}, nullptr);
  }
};

TEST_F(BlockSchedulerTest, ABlockSimulatedAloneIsTheSweepsBlock) {
  const OwnedRunBlock block = simulate_block(experiment, registry, 90, 30);
  EXPECT_EQ(block.records, unbroken_blocks.blocks[3].records);
  EXPECT_EQ(block.starts, unbroken_blocks.blocks[3].starts);
  EXPECT_TRUE(block.totals.empty());
  expect_same_totals(block.block_totals, unbroken_blocks.blocks[3].block_totals);
}

// Blocks go out in order and come back in reverse order: the sink still sees them in run order,
// each with the cumulative totals of the unbroken sweep, and the outcome is the unbroken one.
TEST_F(BlockSchedulerTest, BlocksBackInAnyOrderAreHandedOffInRunOrder) {
  RecordingSink sink;
  std::vector<SweepProgress> progress;
  SweepOptions options = in_blocks_of_30(&sink);
  options.progress = [&](const SweepProgress& p) { progress.push_back(p); };
  BlockScheduler scheduler(experiment, options, 100);
  std::vector<BlockRange> out;
  while (const std::optional<BlockRange> range = scheduler.take(false)) {
    out.push_back(*range);
  }
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(out[9].first_run, 270u);
  EXPECT_FALSE(scheduler.settled());
  for (auto range = out.rbegin(); range != out.rend(); ++range) {
    scheduler.deliver(simulated(*range));
    EXPECT_EQ(sink.blocks.size(), range == out.rend() - 1 ? 10u : 0u) << "nothing before block 0 is back";
  }
  ASSERT_TRUE(scheduler.settled());
  expect_same_blocks(unbroken_blocks.blocks, sink.blocks);
  const SweepOutcome outcome = scheduler.outcome(3);
  expect_same_totals(unbroken.totals, outcome.totals);
  EXPECT_EQ(outcome.runs_done, 300u);
  EXPECT_FALSE(outcome.interrupted);
  EXPECT_EQ(outcome.missions, unbroken.missions);
  EXPECT_EQ(outcome.replans, unbroken.replans);
  EXPECT_EQ(outcome.missions_simulated, unbroken.missions_simulated);
  EXPECT_EQ(outcome.threads, 3);
  ASSERT_EQ(progress.size(), 10u);
  EXPECT_EQ(progress.back().runs_done, 300u);
  EXPECT_EQ(progress.back().runs_total, 300u);
}

// A resumed sweep: the blocks after run 150, from the totals the unbroken sweep had there.
TEST_F(BlockSchedulerTest, AResumedSweepContinuesFromItsTotals) {
  SweepOptions options = in_blocks_of_30();
  options.first_run = 150;
  options.initial_totals = unbroken_blocks.blocks[4].totals;
  BlockScheduler scheduler(experiment, options, 100);
  std::vector<BlockRange> out;
  while (const std::optional<BlockRange> range = scheduler.take(false)) {
    out.push_back(*range);
  }
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out.front().first_run, 150u);
  std::swap(out[0], out[3]);
  for (const BlockRange& range : out) {
    scheduler.deliver(simulated(range));
  }
  const SweepOutcome outcome = scheduler.outcome(1);
  expect_same_totals(unbroken.totals, outcome.totals);
  EXPECT_EQ(outcome.missions_simulated, 150 * experiment.cells().size());
}

// At most `window` blocks are out or waiting: the next goes out when the first is handed off.
TEST_F(BlockSchedulerTest, TheWindowBoundsTheBlocksOutAndWaiting) {
  SweepOptions options = in_blocks_of_30();
  BlockScheduler scheduler(experiment, options, 2);
  const std::optional<BlockRange> first = scheduler.take(false);
  const std::optional<BlockRange> second = scheduler.take(false);
  ASSERT_TRUE(first && second);
  EXPECT_FALSE(scheduler.take(false)) << "the window of two is full";
  scheduler.deliver(simulated(*second));
  EXPECT_FALSE(scheduler.take(false)) << "block 1 waits for block 0: still two";
  scheduler.deliver(simulated(*first));
  const std::optional<BlockRange> third = scheduler.take(false);
  ASSERT_TRUE(third);
  EXPECT_EQ(third->first_run, 60u);
}

// The failure of the lowest block is the sweep's, whatever the order failures arrive in; the
// blocks before it are handed off, those after it are not.
TEST_F(BlockSchedulerTest, TheLowestFailedBlockIsTheSweepsFailure) {
  RecordingSink sink;
  SweepOptions options = in_blocks_of_30(&sink);
  BlockScheduler scheduler(experiment, options, 100);
  std::vector<BlockRange> out;
  for (int i = 0; i < 5; ++i) {
    out.push_back(*scheduler.take(false));
  }
  scheduler.fail(out[3].first_run, std::make_exception_ptr(std::runtime_error("block 3")));
  EXPECT_FALSE(scheduler.take(false)) << "nothing goes out after a failure";
  scheduler.deliver(simulated(out[4]));
  scheduler.fail(out[2].first_run, std::make_exception_ptr(std::runtime_error("block 2")));
  scheduler.deliver(simulated(out[1]));
  EXPECT_FALSE(scheduler.settled()) << "block 0 is still out";
  scheduler.deliver(simulated(out[0]));
  ASSERT_TRUE(scheduler.settled());
  ASSERT_EQ(sink.blocks.size(), 2u);
  EXPECT_EQ(sink.blocks[1].first_run, 30u);
  try {
    (void)scheduler.outcome(1);
    FAIL() << "no failure rethrown";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "block 2");
  }
}

// A failing sink (a full disk) fails the sweep at that block.
TEST_F(BlockSchedulerTest, ASinkFailureIsTheFailureOfItsBlock) {
  struct FullDisk final : SweepSink {
    void write_block(const RunBlock& block) override {
      if (block.first_run == 30) {
        throw InputError("journal", "", "no space left on device");
      }
    }
  } sink;
  SweepOptions options = in_blocks_of_30(&sink);
  BlockScheduler scheduler(experiment, options, 100);
  const BlockRange first = *scheduler.take(false);
  const BlockRange second = *scheduler.take(false);
  scheduler.deliver(simulated(first));
  scheduler.deliver(simulated(second));
  EXPECT_FALSE(scheduler.take(false));
  ASSERT_TRUE(scheduler.settled());
  EXPECT_THROW((void)scheduler.outcome(1), InputError);
}

// A stop request: nothing more goes out, the blocks out are still handed off, and the outcome
// says it was interrupted after them.
TEST_F(BlockSchedulerTest, AStopLetsTheBlocksOutComeBack) {
  std::atomic<bool> stop{false};
  SweepOptions options = in_blocks_of_30();
  options.stop_requested = &stop;
  BlockScheduler scheduler(experiment, options, 100);
  const BlockRange first = *scheduler.take(false);
  const BlockRange second = *scheduler.take(false);
  stop = true;
  EXPECT_FALSE(scheduler.take(true)) << "a waiting take ends at a stop";
  EXPECT_FALSE(scheduler.settled());
  scheduler.deliver(simulated(second));
  scheduler.deliver(simulated(first));
  ASSERT_TRUE(scheduler.settled());
  const SweepOutcome outcome = scheduler.outcome(1);
  EXPECT_TRUE(outcome.interrupted);
  EXPECT_EQ(outcome.runs_done, 60u);
  EXPECT_EQ(outcome.totals[0].runs, 60u);
}

// As rank 0 runs it: two threads take, simulate and deliver blocks while a third hands them off;
// the sink sees the unbroken sweep's blocks, in order, and the outcome is the unbroken one.
TEST_F(BlockSchedulerTest, HandedOffOnAThreadOfItsOwnWhileOthersDeliver) {
  RecordingSink sink;
  SweepOptions options = in_blocks_of_30(&sink);
  BlockScheduler scheduler(experiment, options, 3, HandOff::on_a_thread_of_its_own);
  const auto simulate = [&] {
    while (const std::optional<BlockRange> range = scheduler.take(true)) {
      scheduler.deliver(simulated(*range));
    }
  };
  {
    std::thread hand_off([&] { scheduler.hand_off_until_settled(); });
    std::thread first(simulate), second(simulate);
    first.join();
    second.join();
    hand_off.join();
  }
  ASSERT_TRUE(scheduler.settled());
  expect_same_blocks(unbroken_blocks.blocks, sink.blocks);
  expect_same_totals(unbroken.totals, scheduler.outcome(2).totals);
}

// Given up (rank 0 failed): nothing more goes out or is handed off, and it settles at once.
TEST_F(BlockSchedulerTest, AnAbandonedSweepSettlesWithBlocksStillOut) {
  RecordingSink sink;
  SweepOptions options = in_blocks_of_30(&sink);
  BlockScheduler scheduler(experiment, options, 100, HandOff::on_a_thread_of_its_own);
  const BlockRange first = *scheduler.take(false);
  (void)scheduler.take(false);
  scheduler.abandon();
  EXPECT_TRUE(scheduler.settled());
  EXPECT_FALSE(scheduler.take(false));
  scheduler.deliver(simulated(first)); // a late block is dropped
  scheduler.hand_off_until_settled();
  EXPECT_TRUE(sink.blocks.empty());
}

// A stop on a rank: its block is given up between runs (no partial block reaches the sink), and
// rank 0's scheduler, told so, ends the sweep interrupted after the blocks that were back.
TEST_F(BlockSchedulerTest, ABlockGivenUpAtAStopInterruptsTheSweepBeforeIt) {
  const std::atomic<bool> stop{true};
  EXPECT_FALSE(simulate_block_unless(experiment, registry, 0, 30, &stop));
  const std::atomic<bool> go_on{false};
  ASSERT_TRUE(simulate_block_unless(experiment, registry, 0, 30, &go_on));

  RecordingSink sink;
  SweepOptions options = in_blocks_of_30(&sink);
  BlockScheduler scheduler(experiment, options, 100);
  const BlockRange first = *scheduler.take(false);
  ASSERT_TRUE(scheduler.take(false)); // the second block, given up below
  const BlockRange third = *scheduler.take(false);
  scheduler.deliver(simulated(first));
  scheduler.drop(); // the second block
  EXPECT_FALSE(scheduler.take(false)) << "nothing goes out after a block is given up";
  scheduler.deliver(simulated(third));
  ASSERT_TRUE(scheduler.settled());
  const SweepOutcome outcome = scheduler.outcome(1);
  EXPECT_TRUE(outcome.interrupted);
  EXPECT_EQ(outcome.runs_done, 30u);
  ASSERT_EQ(sink.blocks.size(), 1u);
}

// run_sweep's abandon_requested: read before every run, the block in progress dropped.
TEST_F(BlockSchedulerTest, AnAbandonedSweepKeepsOnlyWholeBlocks) {
  RecordingSink sink;
  std::atomic<bool> abandon{false};
  SweepOptions options = in_blocks_of_30(&sink);
  options.abandon_requested = &abandon;
  options.progress = [&](const SweepProgress& progress) {
    if (progress.runs_done == 60) {
      abandon = true;
    }
  };
  const SweepOutcome outcome = run_sweep(experiment, registry, options);
  EXPECT_TRUE(outcome.interrupted);
  EXPECT_GE(outcome.runs_done, 60u);
  EXPECT_LT(outcome.runs_done, 300u);
  EXPECT_EQ(outcome.runs_done % 30, 0u) << "whole blocks only";
  EXPECT_EQ(sink.blocks.size(), outcome.runs_done / 30);
}

} // namespace
} // namespace hazsim::testing
