#include "hazsim/engine/sweep.hpp"

#include "hazsim/engine/world.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/version.hpp"
#include "hazsim/engine/world.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>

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

void add_block_totals(const Experiment& experiment, const RunBlock& block, std::vector<CellTotals>& totals) {
  const std::size_t cells = block.cells;
  std::vector<std::optional<std::size_t>> baseline(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    baseline[c] = experiment.baseline_cell(c);
  }
  for (std::uint64_t r = 0; r < block.runs; ++r) {
    const MissionRecord* row = block.records.data() + r * cells;
    for (std::size_t c = 0; c < cells; ++c) {
      const MissionRecord& record = row[c];
      CellTotals& total = totals[c];
      ++total.runs;
      total.successes += record.success() ? 1 : 0;
      total.hazard += record.end == MissionEnd::hazard ? 1 : 0;
      total.step_cap += record.end == MissionEnd::step_cap ? 1 : 0;
      total.stranded += record.end == MissionEnd::stranded ? 1 : 0;
      total.steps += record.steps;
      total.replans += record.replans;
      total.time += record.time;
      total.path_length += record.path_length;
      if (baseline[c]) {
        const bool a = record.success();
        const bool b = row[*baseline[c]].success();
        PairedCounts& paired = total.versus_baseline;
        (a && b ? paired.both : a ? paired.only_cell : b ? paired.only_baseline : paired.neither) += 1;
      }
    }
  }
}

int thread_count() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

} // namespace

namespace {

// One call of run_sweep: the shared state of its OpenMP team. Every thread runs run_blocks; the
// `omp for` and `omp single` inside the member functions bind to that team.
class SweepRun {
public:
  SweepRun(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options)
      : experiment_(experiment), registry_(registry), options_(options), cells_(experiment.cells().size()),
        runs_(experiment.scenario().runs), block_runs_(sweep_block_runs(runs_, options.block_runs)),
        records_(block_runs_ * cells_), starts_(block_runs_) {
    if (options.first_run > runs_ || (options.first_run > 0 && options.initial_totals.size() != cells_)) {
      throw std::logic_error("run_sweep: a resumed sweep needs first_run ≤ runs and the totals of every cell");
    }
    outcome_.totals = options.initial_totals.empty() ? std::vector<CellTotals>(cells_) : options.initial_totals;
    outcome_.runs_done = options.first_run;
    outcome_.threads = thread_count();
  }

  SweepOutcome run() {
#pragma omp parallel default(shared)
    run_blocks();
    if (failure_) {
      std::rethrow_exception(failure_);
    }
    for (const CellTotals& total : outcome_.totals) {
      outcome_.missions += total.runs;
      outcome_.replans += total.replans;
    }
    outcome_.seconds = elapsed();
    return outcome_;
  }

private:
  // Executed by every thread of the team.
  void run_blocks() {
    ThreadState state;
    make_planners(state);
#pragma omp barrier
    for (std::uint64_t first = options_.first_run; first < runs_ && !stop_; first += block_runs_) {
      const std::uint64_t count = std::min(block_runs_, runs_ - first);
#pragma omp for schedule(dynamic, 1)
      for (std::int64_t offset = 0; offset < static_cast<std::int64_t>(count); ++offset) {
        simulate_run(state, first, static_cast<std::size_t>(offset));
      }
#pragma omp single
      hand_off_block(first, count);
      // implicit barrier of `single`: every thread sees `stop_`
    }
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
  void simulate_run(ThreadState& state, std::uint64_t first, std::size_t offset) {
    const std::uint64_t run = first + offset;
    if (run >= failed_run_.load(std::memory_order_relaxed)) {
      return; // a failure is being reported; finish the block quickly
    }
    try {
      sample_world(experiment_, run, state.world);
      starts_[offset] = state.world.start;
      for (std::size_t c = 0; c < cells_; ++c) {
        Planner& planner = *state.planners[experiment_.cells()[c].planner];
        records_[offset * cells_ + c] = simulate_mission(experiment_, c, state.world, planner, state.workspace);
      }
    } catch (...) {
      record_failure(run);
    }
  }

  // The failure of the lowest run wins. Runs after a failed one are skipped, runs before it are
  // not, so the same failure is reported whatever the threads.
  void record_failure(std::uint64_t run) {
#pragma omp critical(hazsim_sweep_failure)
    if (!failure_ || run < failed_run_.load()) {
      failure_ = std::current_exception();
      failed_run_.store(run);
    }
  }

  // On one thread, in run order: the block's totals, the sink, progress, and the stop request.
  void hand_off_block(std::uint64_t first, std::uint64_t count) {
    if (failure_) {
      stop_ = true;
      return;
    }
    const RunBlock block{first,
                         count,
                         cells_,
                         std::span<const MissionRecord>(records_.data(), count * cells_),
                         std::span<const VertexIndex>(starts_.data(), count),
                         std::span<const CellTotals>(outcome_.totals)};
    try {
      add_block_totals(experiment_, block, outcome_.totals);
      if (options_.sink) {
        options_.sink->write_block(block);
      }
      outcome_.runs_done = first + count;
      outcome_.missions_simulated += count * cells_;
      if (options_.progress) {
        options_.progress(SweepProgress{first + count, runs_, elapsed()});
      }
      // Checked only here, between blocks: what the sink holds is then a whole prefix of runs.
      if (options_.stop_requested && options_.stop_requested->load() && outcome_.runs_done < runs_) {
        outcome_.interrupted = true;
        stop_ = true;
      }
    } catch (...) {
      failure_ = std::current_exception();
      stop_ = true;
    }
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
  SweepOutcome outcome_;
  std::vector<MissionRecord> records_; // the current block, [offset · cells + cell]
  std::vector<VertexIndex> starts_;
  std::exception_ptr failure_;
  std::atomic<std::uint64_t> failed_run_{std::numeric_limits<std::uint64_t>::max()};
  bool stop_ = false;
};

} // namespace

SweepOutcome run_sweep(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options) {
  return SweepRun(experiment, registry, options).run();
}

} // namespace hazsim
