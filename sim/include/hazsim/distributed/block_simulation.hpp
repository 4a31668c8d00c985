#pragma once
//! \file block_simulation.hpp
//! One block of a sweep's runs, simulated on this process's threads and kept: what every rank of
//! an MPI job does with a block it is given. The records of run r are those of any other sweep of
//! the experiment (each run's world is drawn from its own random stream), so a block simulated on
//! any rank, by any number of threads, is the same bytes.

#include "hazsim/distributed/block_scheduler.hpp"
#include "hazsim/engine/owned_run_block.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace hazsim {

class Experiment;
class PlannerRegistry;

//! Runs first_run .. first_run + runs − 1 of every cell (of the `running` ones, with a precision
//! target: BlockRange::running), with the block's own totals (OwnedRunBlock::block_totals; its
//! cumulative totals empty). A failure in a mission is rethrown, the lowest run's (as run_sweep does).
OwnedRunBlock simulate_block(const Experiment& experiment, const PlannerRegistry& registry, std::uint64_t first_run,
                             std::uint64_t runs, std::span<const std::uint8_t> running = {});
//! The same, given up (nothing) as soon as `abandon` reads true (never when null): between runs,
//! so within one run's time — how a rank answers a stop while mpirun waits for it to exit.
std::optional<OwnedRunBlock> simulate_block_unless(const Experiment& experiment, const PlannerRegistry& registry,
                                                   std::uint64_t first_run, std::uint64_t runs,
                                                   const std::atomic<bool>* abandon,
                                                   std::span<const std::uint8_t> running = {});

//! What a rank does with a block it is given: simulates it (nothing if abandoned, as above) and,
//! when `shard_directory` is not empty (records "all"), writes its shard there (block_shard.hpp);
//! then what rank 0 is told of it, its totals.
std::optional<FinishedBlock> simulate_and_keep_block(const Experiment& experiment, const PlannerRegistry& registry,
                                                     const BlockRange& range,
                                                     const std::filesystem::path& shard_directory,
                                                     const std::string& inputs_key, const std::atomic<bool>* abandon);

} // namespace hazsim
