#pragma once
//! \file block_scheduler.hpp
//! Rank 0's bookkeeping in a distributed sweep: which block goes out next, and what to do with the
//! blocks that come back. Blocks go out in increasing order to whichever rank asks first (dynamic
//! distribution: a rank that draws cheap blocks takes more of them), at most `window` blocks ahead
//! of the first one not yet handed off, so blocks that come back early wait in bounded memory.
//! Blocks come back in any order, as their totals only (the rank that simulated a block wrote its
//! records to the journal itself, block_shard.hpp), and are handed off in run order — totals, the
//! sink (the journal), progress, the stop request — as run_sweep hands its blocks off, so the
//! outcome, and every file made from it, is the same bytes as one process's sweep. Rank 0's work
//! per block is then the same however many runs and cells the block holds.
//!
//! No MPI here: the message loop (mpi_sweep_runner.hpp) and rank 0's own simulating thread both
//! call it, so every member is thread-safe.

#include "hazsim/engine/sweep.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <vector>

namespace hazsim {

//! Runs first_run .. first_run + runs − 1.
struct BlockRange {
  std::uint64_t first_run = 0;
  std::uint64_t runs = 0;
  std::uint64_t index = 0; //!< first_run / the sweep's block size: the block's number from run 0
  //! The cells it simulates, when cells may stop (cell_stopping.hpp, from the totals of every
  //! block before it); empty: every cell.
  std::vector<std::uint8_t> running = {};
};

//! A block simulated somewhere, as rank 0 learns of it: its runs and its own per-cell totals.
struct FinishedBlock {
  std::uint64_t first_run = 0;
  std::uint64_t runs = 0;
  std::vector<CellTotals> totals; //!< per cell, over this block's runs alone
};

//! Who hands the blocks off. By the delivering thread: deliver() returns once every block it made
//! ready is handed off. On a thread of its own: deliver() only leaves the block, and one thread
//! runs hand_off_until_settled(), so that a thread that delivers — rank 0's message loop, its
//! simulating thread — never waits on the sink (the journal's fsync).
enum class HandOff { by_the_delivering_thread, on_a_thread_of_its_own };

class BlockScheduler {
public:
  //! The sweep of `experiment` as `options` describes it (first_run, initial_totals, block_runs,
  //! end_run, sink, progress, stop_requested are honoured as run_sweep honours them).
  BlockScheduler(const Experiment& experiment, const SweepOptions& options, std::uint64_t window,
                 HandOff hand_off = HandOff::by_the_delivering_thread);

  //! The next block to simulate. Without `wait`: nothing when no block can go out now (the window
  //! is full) or ever; with `wait`, it waits while the window is full, and gives nothing only when
  //! no block will ever go out again (all are out, the sweep stops, or it failed).
  std::optional<BlockRange> take(bool wait);
  //! A block taken before, simulated: kept until every block before it is back, then handed off
  //! (to the sink as a RunBlock whose records are elsewhere).
  void deliver(FinishedBlock block);
  //! A block taken before whose simulation failed. The failure of the lowest such block is the
  //! sweep's; the blocks before it are still handed off when they come back, the ones after are
  //! dropped.
  void fail(std::uint64_t first_run, std::exception_ptr failure);
  //! No block goes out any more; the ones out are still handed off when they come back.
  void request_stop();
  //! A block taken before, given up at a stop: the sweep stops, interrupted before that block
  //! (which never comes back, so no block after it is handed off).
  void drop();
  //! The caller failed and gives the sweep up: nothing goes out or is handed off any more, the
  //! blocks that come back are dropped, and settled() holds once no hand-off is under way.
  void abandon();
  //! With HandOff::on_a_thread_of_its_own, on that one thread: hands blocks off as they become
  //! ready, and returns once settled().
  void hand_off_until_settled();
  //! Every block taken has come back and is handed off (or dropped), and none will go out any more.
  bool settled() const;
  //! After settled(): what run_sweep would return (interrupted when it stopped before the last
  //! run), with `threads` as the threads that simulated; or the sweep's failure, rethrown.
  SweepOutcome outcome(int threads) const;

private:
  std::uint64_t block_index(std::uint64_t first_run) const { return (first_run - first_run_) / block_runs_; }
  void hand_off_ready(std::unique_lock<std::mutex>& lock);
  bool settled_locked() const;
  void hand_off(const FinishedBlock& block); // without the lock, by the one thread handing_off_

  bool stop_seen() const;

  const Experiment& experiment_;
  const SweepOptions& options_;
  const std::uint64_t first_run_, end_run_, block_runs_, blocks_, window_;
  const HandOff hand_off_mode_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::uint64_t next_block_ = 0;                  // the next block to go out
  std::uint64_t handed_off_ = 0;                  // blocks handed off, from block 0
  std::uint64_t out_ = 0;                         // blocks taken and not back yet
  std::map<std::uint64_t, FinishedBlock> waiting_; // back, not yet handed off
  bool stopping_ = false;
  bool handing_off_ = false; // a thread is handing blocks off (the totals and the sink are its)
  bool abandoned_ = false;
  std::optional<std::uint64_t> failed_block_;
  std::exception_ptr failure_;
  std::vector<CellTotals> totals_;
  std::uint64_t runs_done_ = 0;
  std::uint64_t missions_simulated_ = 0;
};

} // namespace hazsim
