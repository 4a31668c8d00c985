#pragma once
//! \file block_messages.hpp
//! What the ranks of a distributed sweep say to each other, as bytes (docs/mpi.md, "Messages").
//! Rank 0 sends a task (a block of a sweep) or shutdown; a rank answers with the simulated block's
//! totals (having written its records to the journal itself), with its failure, or, at a stop, with the block given up; any rank may ask for a stop (it got
//! SIGINT or SIGTERM). Every message
//! names the sweep it belongs to (rank 0 numbers them, 1, 2, … within a job: one per member of a
//! study). Totals are packed field by field, so no padding byte travels; all ranks run the same
//! binary on the same kind of machine, so numbers go as their native bytes.
//!
//! No MPI here: the byte layout is tested without a job.

#include "hazsim/distributed/block_scheduler.hpp"

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace hazsim {

//! The MPI tag of each kind of message.
enum class MessageTag : int {
  task = 1,     //!< rank 0 → rank: simulate this block
  block = 2,    //!< rank → rank 0: the block, simulated: its totals
  failure = 3,  //!< rank → rank 0: the block could not be simulated
  stop = 4,     //!< rank → rank 0: stop the job between blocks (a signal reached this rank)
  shutdown = 5, //!< rank 0 → rank: the job is over
  dropped = 6,  //!< rank → rank 0: the block was given up at a stop (a signal reached this rank)
};

struct TaskMessage {
  std::uint64_t sweep = 0;
  std::string scenario_file; //!< the scenario rank 0 sweeps, as it names it
  std::string inputs_key;    //!< rank 0's sweep_inputs_key: a rank whose inputs differ refuses
  //! Where the rank writes the block's shard (the journal's directory, records "all"); empty: it
  //! keeps no records (records "none").
  std::filesystem::path shard_directory;
  BlockRange range;
};

struct BlockMessage {
  std::uint64_t sweep = 0;
  std::uint32_t threads = 1; //!< the threads that simulated it
  FinishedBlock block;       //!< its totals: its records, if kept, are in its shard
};

//! What kind of error a failure was, so that rank 0 rethrows the same kind (and exits the same way).
enum class FailureKind : std::uint8_t { input, usage, planner, internal };

struct FailureMessage {
  std::uint64_t sweep = 0;
  std::uint64_t first_run = 0; //!< of the block that failed
  FailureKind kind = FailureKind::internal;
  std::string message;
};

//! A block given up at a stop.
struct DroppedMessage {
  std::uint64_t sweep = 0;
  std::uint64_t first_run = 0;
};

std::vector<std::byte> encode(const TaskMessage& message);
std::vector<std::byte> encode(const DroppedMessage& message);
std::vector<std::byte> encode(const BlockMessage& message);
std::vector<std::byte> encode(const FailureMessage& message);
//! Each throws std::runtime_error for bytes that are not a whole message of its kind.
TaskMessage decode_task(std::span<const std::byte> bytes);
BlockMessage decode_block(std::span<const std::byte> bytes);
FailureMessage decode_failure(std::span<const std::byte> bytes);
DroppedMessage decode_dropped(std::span<const std::byte> bytes);

//! The failure message of the exception `failure` (of the block at `first_run`).
FailureMessage describe_failure(std::uint64_t sweep, std::uint64_t first_run, std::exception_ptr failure);
//! The failure as rank 0 rethrows it: the same kind (InputError, UsageError, PlannerError,
//! std::runtime_error), its message beginning "rank R: ".
std::exception_ptr failure_from_rank(const FailureMessage& message, int rank);

} // namespace hazsim
