#include "hazsim/distributed/block_scheduler.hpp"

#include "hazsim/engine/cell_stopping.hpp"

#include "hazsim/engine/block_totals.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <algorithm>
#include <stdexcept>

namespace hazsim {

namespace {

std::uint64_t end_run_of(const Experiment& experiment, const SweepOptions& options) {
  const std::uint64_t runs = experiment.scenario().runs;
  return options.end_run > 0 ? std::min(options.end_run, runs) : runs;
}

} // namespace

BlockScheduler::BlockScheduler(const Experiment& experiment, const SweepOptions& options, std::uint64_t window,
                               HandOff hand_off)
    : experiment_(experiment), options_(options), first_run_(options.first_run),
      end_run_(end_run_of(experiment, options)), block_runs_(sweep_block_runs(end_run_, options.block_runs)),
      blocks_(end_run_ > first_run_ ? (end_run_ - first_run_ + block_runs_ - 1) / block_runs_ : 0),
      // When cells may stop (a precision target, comparisons), a block's cells depend on the totals of every block before it, so
      // the next block goes out only once the one before it is handed off.
      window_(cells_may_stop(experiment) ? 1 : std::max<std::uint64_t>(window, 1)), hand_off_mode_(hand_off), runs_done_(options.first_run) {
  const std::size_t cells = experiment.cells().size();
  if (options.first_run > end_run_ || (options.first_run > 0 && options.initial_totals.size() != cells)) {
    throw std::logic_error("BlockScheduler: a resumed sweep needs first_run ≤ runs and the totals of every cell");
  }
  totals_ = options.initial_totals.empty() ? std::vector<CellTotals>(cells) : options.initial_totals;
}

bool BlockScheduler::stop_seen() const {
  return options_.stop_requested != nullptr && options_.stop_requested->load();
}

std::optional<BlockRange> BlockScheduler::take(bool wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    if (stop_seen()) {
      stopping_ = true;
    }
    if (stopping_ || next_block_ == blocks_) {
      return std::nullopt;
    }
    if (next_block_ < handed_off_ + window_) {
      const std::uint64_t first = first_run_ + next_block_ * block_runs_;
      ++next_block_;
      ++out_;
      return BlockRange{first, std::min(block_runs_, end_run_ - first), first / block_runs_,
                        cells_may_stop(experiment_) ? cells_still_running(experiment_, totals_)
                                                         : std::vector<std::uint8_t>{}};
    }
    if (!wait) {
      return std::nullopt;
    }
    // Woken by every block that comes back; the stop flag is also read at least this often.
    changed_.wait_for(lock, std::chrono::milliseconds(100));
  }
}

void BlockScheduler::deliver(FinishedBlock block) {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t index = block_index(block.first_run);
  --out_;
  if (!abandoned_ && (!failed_block_ || index < *failed_block_)) {
    waiting_.emplace(index, std::move(block));
    if (hand_off_mode_ == HandOff::by_the_delivering_thread) {
      hand_off_ready(lock);
    }
  }
  lock.unlock();
  changed_.notify_all();
}

void BlockScheduler::fail(std::uint64_t first_run, std::exception_ptr failure) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t index = block_index(first_run);
    --out_;
    if (!failed_block_ || index < *failed_block_) {
      failed_block_ = index;
      failure_ = std::move(failure);
      waiting_.erase(waiting_.upper_bound(index), waiting_.end());
    }
    stopping_ = true;
  }
  changed_.notify_all();
}

void BlockScheduler::request_stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
}

bool BlockScheduler::settled() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return settled_locked();
}

void BlockScheduler::drop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    --out_;
    stopping_ = true;
  }
  changed_.notify_all();
}

void BlockScheduler::abandon() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    abandoned_ = true;
    stopping_ = true;
    waiting_.clear();
  }
  changed_.notify_all();
}

bool BlockScheduler::settled_locked() const {
  if (abandoned_) {
    return !handing_off_;
  }
  const bool ready = waiting_.contains(handed_off_); // back, next, not yet handed off
  return out_ == 0 && !handing_off_ && !ready && (stopping_ || next_block_ == blocks_);
}

void BlockScheduler::hand_off_until_settled() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    hand_off_ready(lock);
    if (settled_locked()) {
      return;
    }
    // Woken by every block that comes back and every stop; the stop flag is also read this often.
    changed_.wait_for(lock, std::chrono::milliseconds(100));
    if (stop_seen()) {
      stopping_ = true;
    }
  }
}

// The blocks that are back and next in run order, one after the other, by one thread at a time:
// a thread that delivers while another hands off leaves its block to that one. The lock is let go
// while a block is handed off, for the sink may wait on a disk (the journal's fsync) and the other
// ranks' blocks must go on coming and going meanwhile. A failure of the sink (a full disk) is the
// failure of that block: nothing after it is handed off.
void BlockScheduler::hand_off_ready(std::unique_lock<std::mutex>& lock) {
  if (handing_off_) {
    return;
  }
  handing_off_ = true;
  // (The failed block itself never comes back, so the blocks before it are handed off, and none after.)
  for (auto next = waiting_.find(handed_off_); next != waiting_.end(); next = waiting_.find(handed_off_)) {
    const FinishedBlock block = std::move(next->second);
    waiting_.erase(next);
    lock.unlock();
    std::exception_ptr failure;
    try {
      hand_off(block);
    } catch (...) {
      failure = std::current_exception();
    }
    lock.lock();
    if (failure) {
      failed_block_ = handed_off_;
      failure_ = failure;
      waiting_.clear();
      stopping_ = true;
      break;
    }
    ++handed_off_;
    if (stop_seen()) {
      stopping_ = true; // as run_sweep: the request is honoured between blocks
    }
    changed_.notify_all(); // the window moved
  }
  handing_off_ = false;
}

void BlockScheduler::hand_off(const FinishedBlock& block) {
  if (block.totals.size() != totals_.size()) {
    throw std::logic_error("BlockScheduler: a block's totals do not have the experiment's cells");
  }
  add_totals(block.totals, totals_);
  if (options_.sink != nullptr) {
    options_.sink->write_block(RunBlock{block.first_run, block.runs, totals_.size(), {}, {}, totals_, {}, block.totals,
                                        true});
  }
  runs_done_ = block.first_run + block.runs;
  for (const CellTotals& total : block.totals) {
    missions_simulated_ += total.runs; // a skipped run (a cell that had met its target) is no run of it
  }
  if (options_.progress) {
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    options_.progress(SweepProgress{runs_done_, end_run_, seconds});
  }
}

SweepOutcome BlockScheduler::outcome(int threads) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failure_) {
    std::rethrow_exception(failure_);
  }
  SweepOutcome outcome;
  outcome.totals = totals_;
  outcome.runs_done = runs_done_;
  outcome.blocks = handed_off_;
  outcome.interrupted = runs_done_ < end_run_;
  count_missions_and_replans(outcome);
  outcome.missions_simulated = missions_simulated_;
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  outcome.threads = threads;
  return outcome;
}

} // namespace hazsim
