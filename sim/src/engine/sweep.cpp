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

SweepOutcome run_sweep(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const Scenario& scenario = experiment.scenario();
  const std::size_t cells = experiment.cells().size();
  const std::uint64_t runs = scenario.runs;
  const std::uint64_t block_runs = sweep_block_runs(runs, options.block_runs);
  if (options.first_run > runs || (options.first_run > 0 && options.initial_totals.size() != cells)) {
    throw std::logic_error("run_sweep: a resumed sweep needs first_run ≤ runs and the totals of every cell");
  }

  SweepOutcome outcome;
  outcome.totals = options.initial_totals.empty() ? std::vector<CellTotals>(cells) : options.initial_totals;
  outcome.runs_done = options.first_run;
  outcome.threads = thread_count();
  std::vector<MissionRecord> records(block_runs * cells);
  std::vector<VertexIndex> starts(block_runs);

  // The failure of the lowest run wins. Runs after a failed one are skipped, runs before it are
  // not, so the same failure is reported whatever the threads. A planner that cannot be made
  // counts as a failure of run 0.
  std::exception_ptr failure;
  std::atomic<std::uint64_t> failed_run{std::numeric_limits<std::uint64_t>::max()};
  bool stop = false;

#pragma omp parallel default(shared)
  {
    ThreadState state;
    try {
      for (const PlannerSpec& spec : scenario.planners) {
        state.planners.push_back(make_planner(registry, spec));
      }
    } catch (...) {
#pragma omp critical(hazsim_sweep_failure)
      if (!failure) {
        failure = std::current_exception();
        failed_run.store(0);
      }
    }
#pragma omp barrier
    for (std::uint64_t first = options.first_run; first < runs && !stop; first += block_runs) {
      const std::uint64_t count = std::min(block_runs, runs - first);
#pragma omp for schedule(dynamic, 1)
      for (std::int64_t offset = 0; offset < static_cast<std::int64_t>(count); ++offset) {
        const std::uint64_t run = first + static_cast<std::uint64_t>(offset);
        if (run >= failed_run.load(std::memory_order_relaxed)) {
          continue; // a failure is being reported; finish the block quickly
        }
        try {
          sample_world(experiment, run, state.world);
          starts[static_cast<std::size_t>(offset)] = state.world.start;
          for (std::size_t c = 0; c < cells; ++c) {
            Planner& planner = *state.planners[experiment.cells()[c].planner];
            records[static_cast<std::size_t>(offset) * cells + c] =
                simulate_mission(experiment, c, state.world, planner, state.workspace);
          }
        } catch (...) {
#pragma omp critical(hazsim_sweep_failure)
          if (run < failed_run.load()) {
            failure = std::current_exception();
            failed_run.store(run);
          }
        }
      }
#pragma omp single
      {
        if (failure) {
          stop = true;
        } else {
          const RunBlock block{first,
                               count,
                               cells,
                               std::span<const MissionRecord>(records.data(), count * cells),
                               std::span<const VertexIndex>(starts.data(), count),
                               std::span<const CellTotals>(outcome.totals)};
          try {
            add_block_totals(experiment, block, outcome.totals);
            if (options.sink) {
              options.sink->write_block(block);
            }
            outcome.runs_done = first + count;
            outcome.missions_simulated += count * cells;
            if (options.progress) {
              const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - started;
              options.progress(SweepProgress{first + count, runs, elapsed.count()});
            }
            // Checked only here, between blocks: what the sink holds is then a whole prefix of runs.
            if (options.stop_requested && options.stop_requested->load() && outcome.runs_done < runs) {
              outcome.interrupted = true;
              stop = true;
            }
          } catch (...) {
            failure = std::current_exception();
            stop = true;
          }
        }
      } // implicit barrier: every thread sees `stop`
    }
  }
  if (failure) {
    std::rethrow_exception(failure);
  }
  for (const CellTotals& total : outcome.totals) {
    outcome.missions += total.runs;
    outcome.replans += total.replans;
  }
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - started;
  outcome.seconds = elapsed.count();
  return outcome;
}

} // namespace hazsim
