#include "hazsim/engine/sweep.hpp"

#include "hazsim/engine/block_totals.hpp"
#include "hazsim/engine/cell_stopping.hpp"
#include "hazsim/engine/metric_row.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/fault_injection.hpp"
#include "hazsim/core/version.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {

std::uint64_t sweep_block_runs(std::uint64_t runs, std::uint64_t requested) {
  if (requested > 0) {
    return std::min(requested, runs);
  }
  // About twenty blocks give a live progress display; 2¹⁵ runs bound a block's records
  // (32 bytes each) to 1 MiB per cell.
  constexpr std::uint64_t most = 1u << 15;
  return std::clamp<std::uint64_t>((runs + 19) / 20, 1, std::min(most, runs));
}

namespace {

// Everything one thread needs to simulate missions: its own planners, world and work arrays.
struct ThreadState {
  std::vector<std::unique_ptr<Planner>> planners; // one per planner spec
  World world;
  MissionWorkspace workspace;
};

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

} // namespace

namespace {

// One call of run_sweep: the shared state of its OpenMP team. Every thread runs run_all.
//
// Runs are taken one at a time, in increasing order, from one counter shared by the team; there is
// no barrier at the end of a block. A run's records go to its block's buffer (two buffers: the
// block being handed off and the next), the thread that finishes a block's last run hands that
// block off once the blocks before it are handed off, and a thread that would start a block two
// ahead of the last handed-off one waits for its buffer. So the threads stay busy across block
// ends (a barrier per block left all but one idle while the slowest run of each block finished,
// and while one thread handed the block off), and the sink still sees every block once, whole,
// in run order: the outcome is the same bytes whatever the threads.
class SweepRun {
public:
  SweepRun(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options)
      : experiment_(experiment), registry_(registry), options_(options), cells_(experiment.cells().size()),
        runs_(options.end_run > 0 ? std::min(options.end_run, experiment.scenario().runs) : experiment.scenario().runs), block_runs_(sweep_block_runs(runs_, options.block_runs)),
        metric_row_(MetricRow::of(experiment)), next_run_(options.first_run) {
    if (options.first_run > runs_ || (options.end_run > 0 && options.end_run <= options.first_run) || (options.first_run > 0 && options.initial_totals.size() != cells_)) {
      throw std::logic_error("run_sweep: a resumed sweep needs first_run ≤ runs (< end_run) and the totals of every cell");
    }
    for (BlockBuffer& buffer : buffers_) {
      buffer.records.resize(block_runs_ * cells_);
      buffer.starts.resize(block_runs_);
      buffer.metrics.resize(block_runs_ * metric_row_.width());
    }
    outcome_.totals = options.initial_totals.empty() ? std::vector<CellTotals>(cells_) : options.initial_totals;
    running_ = options.running.empty() ? cells_still_running(experiment, outcome_.totals) : options.running;
    outcome_.runs_done = options.first_run;
    outcome_.threads = thread_count();
  }

  SweepOutcome run() {
#pragma omp parallel default(shared)
    run_all();
    if (failure_) {
      std::rethrow_exception(failure_);
    }
    if (abandoned_.load() && outcome_.runs_done < runs_) {
      outcome_.interrupted = true;
    }
    count_missions_and_replans(outcome_);
    outcome_.seconds = elapsed();
    return outcome_;
  }

private:
  // A block's records while its runs are simulated, [offset · cells + cell], and how many are done.
  struct BlockBuffer {
    std::vector<MissionRecord> records;
    std::vector<VertexIndex> starts;
    std::vector<double> metrics; // [offset · metric row width + MetricRow offset]
    std::atomic<std::uint64_t> finished{0};
  };
  static constexpr std::uint64_t kBuffers = 2;

  std::uint64_t block_of(std::uint64_t run) const { return (run - options_.first_run) / block_runs_; }
  std::uint64_t block_first(std::uint64_t block) const { return options_.first_run + block * block_runs_; }
  std::uint64_t block_count(std::uint64_t block) const {
    return std::min(block_runs_, runs_ - block_first(block));
  }

  // Executed by every thread of the team.
  void run_all() {
    ThreadState state;
    make_planners(state);
#pragma omp barrier
    while (!stop_.load(std::memory_order_acquire)) {
      const std::uint64_t run = next_run_.fetch_add(1, std::memory_order_relaxed);
      if (run >= runs_) {
        break;
      }
      if (options_.abandon_requested != nullptr && options_.abandon_requested->load(std::memory_order_relaxed)) {
        abandoned_.store(true, std::memory_order_relaxed); // the block in progress is dropped
        stop();
        break;
      }
      const std::uint64_t block = block_of(run);
      // Its buffer is free once the block two before it is handed off. When cells may stop
      // the block also waits for the one before it, whose totals decide which cells it runs.
      const std::uint64_t ahead = stopping_ ? 1 : kBuffers;
      if (!wait_for([&] { return handed_off_.load(std::memory_order_acquire) + ahead > block; })) {
        break;
      }
      BlockBuffer& buffer = buffers_[block % kBuffers];
      simulate_run(state, run, buffer, static_cast<std::size_t>(run - block_first(block)));
      if (fault_points_) {
        reach_fault_point("run-simulated", run); // before the run counts: its block cannot be handed off
      }
      if (buffer.finished.fetch_add(1, std::memory_order_acq_rel) + 1 == block_count(block)) {
        // The block's last run: hand it off after the blocks before it.
        if (!wait_for([&] { return handed_off_.load(std::memory_order_acquire) == block; })) {
          break;
        }
        hand_off_block(block, buffer);
      }
    }
  }

  // Waits until `ready` or the sweep stops; false when it stopped. Almost always `ready` holds at
  // once, so it is read first without the lock (handed_off_ and stop_ are atomic for that).
  template <class Ready> bool wait_for(Ready ready) {
    if (ready() && !stop_.load(std::memory_order_acquire)) {
      return true;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    handed_off_changed_.wait(lock, [&] { return ready() || stop_.load(std::memory_order_relaxed); });
    return !stop_.load(std::memory_order_relaxed);
  }

  void stop() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_.store(true, std::memory_order_release);
    }
    handed_off_changed_.notify_all();
  }

  // Each thread's own planners; one that cannot be made counts as a failure of run 0.
  void make_planners(ThreadState& state) {
    try {
      for (const PlannerSpec& spec : experiment_.scenario().planners) {
        state.planners.push_back(make_planner(registry_, spec));
      }
    } catch (...) {
      record_failure(0);
    }
  }

  // One run in every cell, all in the same world.
  void simulate_run(ThreadState& state, std::uint64_t run, BlockBuffer& buffer, std::size_t offset) {
    if (run >= failed_run_.load(std::memory_order_relaxed)) {
      return; // a failure is being reported; finish the block quickly
    }
    try {
      sample_world(experiment_, run, state.world);
      buffer.starts[offset] = state.world.start;
      double* metrics = buffer.metrics.data() + offset * metric_row_.width();
      for (std::size_t c = 0; c < cells_; ++c) {
        const std::span<double> cell_metrics(metrics + metric_row_.offset[c], metric_row_.count(c));
        if (!running_[c]) { // the cell met its targets: the run is skipped, not simulated
          buffer.records[offset * cells_ + c] = MissionRecord{kRunSkipped};
          std::fill(cell_metrics.begin(), cell_metrics.end(), std::numeric_limits<double>::quiet_NaN());
          continue;
        }
        Planner& planner = *state.planners[experiment_.cells()[c].planner];
        buffer.records[offset * cells_ + c] =
            simulate_mission(experiment_, c, state.world, planner, state.workspace, nullptr, cell_metrics);
      }
    } catch (...) {
      record_failure(run);
    }
  }

  // The failure of the lowest run wins. Runs are taken in increasing order and every run taken is
  // finished, so when a block is complete every run before its end has been simulated: whether it
  // saw a failure is known, and the same failure is reported whatever the threads.
  void record_failure(std::uint64_t run) {
#pragma omp critical(hazsim_sweep_failure)
    if (!failure_ || run < failed_run_.load()) {
      failure_ = std::current_exception();
      failed_run_.store(run);
    }
  }

  // On one thread at a time, in block order: the block's totals, the sink, progress, and the stop
  // request. A block at or after a failed run is not handed on, and the sweep stops there.
  void hand_off_block(std::uint64_t index, BlockBuffer& buffer) {
    const std::uint64_t first = block_first(index);
    const std::uint64_t count = block_count(index);
    if (failed_run_.load() < first + count) {
      stop();
      return;
    }
    block_totals_.assign(cells_, CellTotals{});
    const RunBlock block{first,
                         count,
                         cells_,
                         std::span<const MissionRecord>(buffer.records.data(), count * cells_),
                         std::span<const VertexIndex>(buffer.starts.data(), count),
                         std::span<const CellTotals>(outcome_.totals),
                         std::span<const double>(buffer.metrics.data(), count * metric_row_.width()),
                         std::span<const CellTotals>(block_totals_)};
    try {
      // The block's own totals are what a shard of it keeps; the cumulative ones are the same bits
      // as adding its records to them directly (exact sums).
      add_block_totals(experiment_, block, block_totals_);
      add_totals(block_totals_, outcome_.totals);
      if (options_.sink) {
        options_.sink->write_block(block);
      }
      outcome_.runs_done = first + count;
      ++outcome_.blocks;
      outcome_.missions_simulated += count * static_cast<std::uint64_t>(std::count(running_.begin(), running_.end(), 1));
      if (stopping_) { // for the next block, which no thread starts before this one is handed off
        running_ = cells_still_running(experiment_, outcome_.totals);
      }
      if (options_.progress) {
        options_.progress(SweepProgress{first + count, runs_, elapsed()});
      }
    } catch (...) {
      record_failure(first); // the sink's failure: nothing after this block's first run is kept
      stop();
      return;
    }
    buffer.finished.store(0, std::memory_order_relaxed);
    // Checked only here, between blocks: what the sink holds is then a whole prefix of runs.
    if (options_.stop_requested && options_.stop_requested->load() && outcome_.runs_done < runs_) {
      outcome_.interrupted = true;
      stop();
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      handed_off_.fetch_add(1, std::memory_order_release);
    }
    handed_off_changed_.notify_all();
  }

  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  }

  const Experiment& experiment_;
  const PlannerRegistry& registry_;
  const SweepOptions& options_;
  const std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  const std::size_t cells_;
  const std::uint64_t runs_;
  const std::uint64_t block_runs_;
  const MetricRow metric_row_;
  const bool fault_points_ = fault_points_requested(); // read once: a run is too short to read the environment
  const bool stopping_ = cells_may_stop(experiment_); // cells may stop (cell_stopping.hpp)
  std::vector<std::uint8_t> running_; // the cells the block being simulated runs; written between blocks
  SweepOutcome outcome_; // written by the thread handing a block off, one at a time
  std::vector<CellTotals> block_totals_; // the block being handed off alone, per cell (by the same thread)
  std::array<BlockBuffer, kBuffers> buffers_;
  std::atomic<std::uint64_t> next_run_;
  // Changes of handed_off_ and stop_ are made under mutex_, so a waiting thread cannot miss one.
  std::mutex mutex_;
  std::condition_variable handed_off_changed_;
  std::atomic<std::uint64_t> handed_off_{0}; // blocks handed off by this call
  std::exception_ptr failure_;
  std::atomic<std::uint64_t> failed_run_{std::numeric_limits<std::uint64_t>::max()};
  std::atomic<bool> stop_{false};
  std::atomic<bool> abandoned_{false}; // options_.abandon_requested was seen
};

} // namespace

SweepOutcome run_sweep(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options) {
  return SweepRun(experiment, registry, options).run();
}

} // namespace hazsim
