// Rank 0's work per block in an MPI sweep (docs/mpi.md, "Scaling to a cluster"), without a job:
// decoding a block message and handing the block off through the scheduler (its records added to
// the totals in run order), and a rank's encoding of it. Blocks of the paper's sweep
// (scenarios/iros22.toml, 64 cells); needs the perception caches (make experiment).

#include "hazsim/core/paths.hpp"
#include "hazsim/distributed/block_messages.hpp"
#include "hazsim/distributed/block_scheduler.hpp"
#include "hazsim/distributed/block_simulation.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include <benchmark/benchmark.h>

#include <exception>
#include <memory>

namespace {

using namespace hazsim;

constexpr std::uint64_t kBlockRuns = 1000;

struct PaperSweep {
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded;
  OwnedRunBlock block; // runs 0 .. kBlockRuns − 1
  std::string error;

  PaperSweep() {
    try {
      loaded = load_experiment(paths::home_directory() / "scenarios" / "iros22.toml", ExperimentFiles{}, registry, {});
      block = simulate_block(*loaded->experiment, registry, 0, kBlockRuns);
    } catch (const std::exception& failure) {
      error = failure.what();
    }
  }
};

const PaperSweep& paper_sweep() {
  static const PaperSweep sweep;
  return sweep;
}

void set_counters(benchmark::State& state, const OwnedRunBlock& block, std::size_t bytes) {
  const auto records = static_cast<double>(block.records.size());
  state.counters["records_per_s"] = benchmark::Counter(records, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes_per_block"] = static_cast<double>(bytes);
  state.counters["records_per_block"] = records;
}

// A rank: the simulated block as message bytes.
void BM_EncodeBlock(benchmark::State& state) {
  const PaperSweep& sweep = paper_sweep();
  if (!sweep.error.empty()) {
    state.SkipWithError(sweep.error.c_str());
    return;
  }
  const BlockMessage message{1, 1, sweep.block};
  std::size_t bytes = 0;
  for (auto _ : state) {
    const std::vector<std::byte> encoded = encode(message);
    bytes = encoded.size();
    benchmark::DoNotOptimize(encoded.data());
  }
  set_counters(state, sweep.block, bytes);
}
BENCHMARK(BM_EncodeBlock)->Unit(benchmark::kMicrosecond);

// Rank 0: decode the message and hand the block off (totals in run order; no sink here, the
// journal's cost is the file system's). The same block is handed off as every block of a long
// sweep, so the scheduler is made once for as many blocks as the benchmark runs.
void BM_RankZeroHandOff(benchmark::State& state) {
  const PaperSweep& sweep = paper_sweep();
  if (!sweep.error.empty()) {
    state.SkipWithError(sweep.error.c_str());
    return;
  }
  const std::vector<std::byte> bytes = encode(BlockMessage{1, 1, sweep.block});
  SweepOptions options;
  options.block_runs = kBlockRuns;
  options.end_run = sweep.loaded->experiment->scenario().runs; // one block: the scenario's 1000 runs
  for (auto _ : state) {
    BlockScheduler scheduler(*sweep.loaded->experiment, options, 2);
    benchmark::DoNotOptimize(scheduler.take(false)); // the one block, out
    BlockMessage message = decode_block(bytes);
    scheduler.deliver(std::move(message.block));
    benchmark::DoNotOptimize(scheduler.settled());
  }
  set_counters(state, sweep.block, bytes.size());
}
BENCHMARK(BM_RankZeroHandOff)->Unit(benchmark::kMicrosecond);

} // namespace

namespace {

// A rank's cost of one block beyond its missions: simulate_block starts a partial sweep (an
// OpenMP team, each thread's planners and work arrays) for every block; a block of R runs here
// against R runs of a block of 1000.
void BM_SimulateBlock(benchmark::State& state) {
  const PaperSweep& sweep = paper_sweep();
  if (!sweep.error.empty()) {
    state.SkipWithError(sweep.error.c_str());
    return;
  }
  const auto runs = static_cast<std::uint64_t>(state.range(0));
  for (auto _ : state) {
    benchmark::DoNotOptimize(simulate_block(*sweep.loaded->experiment, sweep.registry, 0, runs).records.data());
  }
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateBlock)->Arg(1)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

} // namespace
