// distributed/block_messages.hpp: what MPI ranks send each other, as bytes, without a job.

#include "hazsim/distributed/block_messages.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/planners/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace hazsim {
namespace {

BlockMessage sample_block() {
  BlockMessage message;
  message.sweep = 7;
  message.threads = 32;
  FinishedBlock& block = message.block;
  block.first_run = 1'000'000'000'000ull;
  block.runs = 2;
  block.totals.resize(3);
  for (std::uint32_t c = 0; c < 3; ++c) {
    CellTotals& total = block.totals[c];
    total.runs = 2;
    total.successes = c;
    total.steps = 4'000'000'000'000ull + c;
    total.trapped = c;
    total.versus_baseline = PairedCounts{1, c, 2, 3};
    total.versus_compared = PairedCounts{c, 5, 6, 7};
    total.time.add(0.1 * c + 1e-300);
    total.time.add(std::numeric_limits<double>::max() / (c + 1));
    total.path_length.add(std::numeric_limits<double>::denorm_min());
  }
  return message;
}

// The totals, their exact sums digit for digit, are what a block's message carries: no record.
TEST(BlockMessages, ABlocksTotalsRoundTripExactly) {
  const BlockMessage sent = sample_block();
  const std::vector<std::byte> bytes = encode(sent);
  const BlockMessage received = decode_block(bytes);
  EXPECT_EQ(received.sweep, 7u);
  EXPECT_EQ(received.threads, 32u);
  EXPECT_EQ(received.block.first_run, sent.block.first_run);
  EXPECT_EQ(received.block.runs, 2u);
  ASSERT_EQ(received.block.totals.size(), 3u);
  EXPECT_TRUE(received.block.totals == sent.block.totals);
  EXPECT_EQ(received.block.totals[2].versus_compared.only_cell, 5u);
  EXPECT_EQ(received.block.totals[0].path_length.value(), std::numeric_limits<double>::denorm_min());
  // The same size however many runs the block holds.
  BlockMessage bigger = sent;
  bigger.block.runs = 1'000'000;
  EXPECT_EQ(encode(bigger).size(), bytes.size());
}

TEST(BlockMessages, TasksAndFailuresRoundTrip) {
  const TaskMessage task{3, "study/scenarios/007-narrow.toml", std::string(64, 'a'), "out/sweep.journal",
                         BlockRange{150, 50, 3}};
  const TaskMessage got = decode_task(encode(task));
  EXPECT_EQ(got.sweep, 3u);
  EXPECT_EQ(got.scenario_file, task.scenario_file);
  EXPECT_EQ(got.inputs_key, task.inputs_key);
  EXPECT_EQ(got.range.first_run, 150u);
  EXPECT_EQ(got.range.runs, 50u);
  EXPECT_EQ(got.range.index, 3u);
  EXPECT_EQ(got.shard_directory, "out/sweep.journal");
  EXPECT_TRUE(got.range.running.empty()); // every cell
  // With a precision target the task says which cells the block runs.
  const TaskMessage masked{3, "s.toml", std::string(64, 'a'), "", BlockRange{150, 50, 3, {1, 0, 0, 1}}};
  EXPECT_EQ(decode_task(encode(masked)).range.running, (std::vector<std::uint8_t>{1, 0, 0, 1}));
  const FailureMessage failure{3, 150, FailureKind::planner, "planner 'x' answered vertex 9"};
  const FailureMessage back = decode_failure(encode(failure));
  EXPECT_EQ(back.first_run, 150u);
  EXPECT_EQ(back.kind, FailureKind::planner);
  EXPECT_EQ(back.message, failure.message);
}

TEST(BlockMessages, DamagedBytesAreRefused) {
  std::vector<std::byte> bytes = encode(sample_block());
  for (const std::size_t keep : {std::size_t{0}, std::size_t{11}, bytes.size() / 2, bytes.size() - 1}) {
    EXPECT_THROW(decode_block(std::span<const std::byte>(bytes.data(), keep)), std::runtime_error) << keep;
  }
  std::vector<std::byte> longer = bytes;
  longer.push_back(std::byte{0});
  EXPECT_THROW(decode_block(longer), std::runtime_error) << "a trailing byte";
  EXPECT_THROW(decode_task(bytes), std::runtime_error) << "a block is not a task";
  std::vector<std::byte> more_cells = bytes;
  more_cells[8 + 4 + 8 + 8] = std::byte{4}; // the cell count: 4 cells' totals are not there
  EXPECT_THROW(decode_block(more_cells), std::runtime_error);
}

// A rank's error is rethrown on rank 0 as the same kind, naming the rank.
TEST(BlockMessages, FailuresKeepTheirKindAndNameTheRank) {
  const auto through = [](std::exception_ptr error) {
    return failure_from_rank(decode_failure(encode(describe_failure(1, 0, std::move(error)))), 2);
  };
  const auto message_of = [](std::exception_ptr error) {
    try {
      std::rethrow_exception(std::move(error));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
  };
  const std::exception_ptr input = through(std::make_exception_ptr(InputError("maps/a.json", "links[3]", "bad")));
  EXPECT_THROW(std::rethrow_exception(input), InputError);
  EXPECT_EQ(message_of(input), "rank 2: maps/a.json: links[3]: bad");
  EXPECT_THROW(std::rethrow_exception(through(std::make_exception_ptr(PlannerError("p")))), PlannerError);
  const std::exception_ptr usage = through(std::make_exception_ptr(UsageError("u")));
  EXPECT_THROW(std::rethrow_exception(usage), UsageError);
  EXPECT_THROW(std::rethrow_exception(usage), UsageError);
  try {
    std::rethrow_exception(usage);
  } catch (const PlannerError&) {
    ADD_FAILURE() << "a UsageError is not a PlannerError";
  } catch (const UsageError&) {
  }
  const std::exception_ptr internal = through(std::make_exception_ptr(std::logic_error("bug")));
  EXPECT_EQ(message_of(internal), "rank 2: bug");
  try {
    std::rethrow_exception(internal);
  } catch (const UsageError&) {
    ADD_FAILURE() << "an internal error stays internal";
  } catch (const std::runtime_error&) {
  }
}

} // namespace
} // namespace hazsim
