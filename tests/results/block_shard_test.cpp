// results/block_shard.hpp: a block's shard in the journal — what an MPI rank writes for each block
// it simulates — reads back as the block, refuses to stand for another block or another sweep, and
// a journal told of a shard that is not there says so, naming the file.

#include "hazsim/results/block_shard.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/distributed/block_simulation.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/results/sweep_journal.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sweep_resume_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim::testing {
namespace {

using ::testing::HasSubstr;

class BlockShardTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded =
      load_experiment(inputs.write_scenario(resume_scenario(inputs, 100)), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  const std::string key = sweep_inputs_key(experiment);
  const fs::path directory = inputs.dir / "journal";
  OwnedRunBlock block = simulate_block(experiment, registry, 40, 20); // the third block of 20

  BlockShardIdentity identity() const { return {40, 20, experiment.cells().size(), key}; }
};

TEST_F(BlockShardTest, AShardReadsBackAsItsBlock) {
  write_block_shard(directory, key, experiment, block.view(), 2);
  EXPECT_EQ(block_shard_path(directory, 40).filename(), "block-0000000000040.h5");
  const OwnedRunBlock back = read_block_shard(open_block_shard(block_shard_path(directory, 40), identity()), experiment,
                                              identity());
  EXPECT_EQ(back.records, block.records);
  EXPECT_EQ(back.starts, block.starts);
  EXPECT_EQ(back.metrics, block.metrics);
  ASSERT_EQ(back.block_totals.size(), block.block_totals.size());
  for (std::size_t c = 0; c < block.block_totals.size(); ++c) {
    EXPECT_TRUE(back.block_totals[c] == block.block_totals[c]) << "cell " << c << ": every count and digit";
  }
}

TEST_F(BlockShardTest, AShardStandsForItsBlockOfItsSweepOnly) {
  write_block_shard(directory, key, experiment, block.view(), 2);
  const fs::path file = block_shard_path(directory, 40);
  BlockShardIdentity other_sweep = identity();
  other_sweep.inputs_key = std::string(64, '0');
  BlockShardIdentity other_block = identity();
  other_block.first_run = 60;
  for (const BlockShardIdentity& wrong : {other_sweep, other_block}) {
    try {
      (void)open_block_shard(file, wrong);
      ADD_FAILURE() << "a shard opened as another block";
    } catch (const InputError& error) {
      EXPECT_THAT(error.what(), HasSubstr(file.string()));
      EXPECT_THAT(error.what(), HasSubstr("does not belong to this journal"));
    }
  }
}

// Rank 0 is told of a block whose shard a rank wrote where rank 0 cannot see it.
TEST_F(BlockShardTest, AJournalToldOfAMissingShardSaysWhere) {
  const fs::path out = inputs.dir / "sweep";
  SweepJournal journal = SweepJournal::create(out, journal_header(experiment, 20), experiment);
  const std::vector<CellTotals> totals = block.block_totals;
  RunBlock told{0, 20, experiment.cells().size(), {}, {}, totals, {}, totals, true};
  try {
    journal.write_block(told);
    FAIL() << "a missing shard was taken as written";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("block-0000000000000.h5"));
    EXPECT_THAT(error.what(), HasSubstr("a file system that all nodes share"));
  }
  EXPECT_EQ(journal.runs_done(), 0u);
}

} // namespace
} // namespace hazsim::testing
