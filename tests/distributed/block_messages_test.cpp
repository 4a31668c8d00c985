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
  OwnedRunBlock& block = message.block;
  block.first_run = 1'000'000'000'000ull;
  block.runs = 2;
  block.cells = 3;
  for (std::uint32_t i = 0; i < 6; ++i) {
    block.records.push_back(MissionRecord{static_cast<MissionEnd>(i % 4), i, 2 * i, 0.1 * i + 1e-300,
                                          std::numeric_limits<double>::max() / (i + 1), 4'000'000'000u - i});
  }
  block.records.back() = MissionRecord{kRunSkipped}; // a run a precision sweep's cell skipped
  block.starts = {5, 4'294'967'295u};
  block.metrics = {-0.0, 1.0 / 3.0, 7.5};
  return message;
}

TEST(BlockMessages, ABlockRoundTripsExactly) {
  const BlockMessage sent = sample_block();
  const BlockMessage received = decode_block(encode(sent));
  EXPECT_EQ(received.sweep, 7u);
  EXPECT_EQ(received.threads, 32u);
  EXPECT_EQ(received.block.first_run, sent.block.first_run);
  EXPECT_EQ(received.block.runs, 2u);
  EXPECT_EQ(received.block.cells, 3u);
  EXPECT_EQ(received.block.records, sent.block.records);
  EXPECT_EQ(received.block.starts, sent.block.starts);
  ASSERT_EQ(received.block.metrics.size(), 3u);
  EXPECT_TRUE(std::signbit(received.block.metrics[0])) << "the bits, not only the value";
  EXPECT_EQ(received.block.metrics, sent.block.metrics);
}

TEST(BlockMessages, TasksAndFailuresRoundTrip) {
  const TaskMessage task{3, "study/scenarios/007-narrow.toml", std::string(64, 'a'), BlockRange{150, 50}};
  const TaskMessage got = decode_task(encode(task));
  EXPECT_EQ(got.sweep, 3u);
  EXPECT_EQ(got.scenario_file, task.scenario_file);
  EXPECT_EQ(got.inputs_key, task.inputs_key);
  EXPECT_EQ(got.range.first_run, 150u);
  EXPECT_EQ(got.range.runs, 50u);
  EXPECT_TRUE(got.range.running.empty()); // every cell
  // With a precision target the task says which cells the block runs.
  const TaskMessage masked{3, "s.toml", std::string(64, 'a'), BlockRange{150, 50, {1, 0, 0, 1}}};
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
  std::vector<std::byte> bad_end = bytes;
  bad_end[8 + 4 + 8 + 8 + 8 + 8] = std::byte{9}; // the first record's end
  EXPECT_THROW(decode_block(bad_end), std::runtime_error);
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
