// Rank 0's work per block in an MPI sweep (docs/mpi.md, "Scaling to a cluster"), without a job:
// decoding a block's message (its per-cell totals: no record travels) and handing the block off
// through the scheduler, for blocks of 10 to 1000 runs; and what a rank does instead, beyond its
// missions: adding the block's records to its totals, encoding them, writing the block's shard.
// Blocks of the paper's sweep (scenarios/iros22.toml, 64 cells); needs the perception caches
// (make experiment).

#include "hazsim/core/paths.hpp"
#include "hazsim/distributed/block_messages.hpp"
#include "hazsim/distributed/block_scheduler.hpp"
#include "hazsim/distributed/block_simulation.hpp"
#include "hazsim/engine/block_totals.hpp"
#include "hazsim/results/block_shard.hpp"
#include "hazsim/scenario/experiment.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include <benchmark/benchmark.h>

#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <unistd.h>

namespace {

using namespace hazsim;

struct PaperSweep {
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded;
  std::string error;

  PaperSweep() {
    try {
      loaded = load_experiment(paths::home_directory() / "scenarios" / "iros22.toml", ExperimentFiles{}, registry, {});
    } catch (const std::exception& failure) {
      error = failure.what();
    }
  }
};

const PaperSweep& paper_sweep() {
  static const PaperSweep sweep;
  return sweep;
}

// Blocks of the paper's sweep by their runs, simulated once each.
const OwnedRunBlock& block_of(std::uint64_t runs) {
  static std::map<std::uint64_t, OwnedRunBlock> blocks;
  auto found = blocks.find(runs);
  if (found == blocks.end()) {
    const PaperSweep& sweep = paper_sweep();
    found = blocks.emplace(runs, simulate_block(*sweep.loaded->experiment, sweep.registry, 0, runs)).first;
  }
  return found->second;
}

void set_counters(benchmark::State& state, const OwnedRunBlock& block, std::size_t bytes) {
  const auto records = static_cast<double>(block.records.size());
  state.counters["records_per_s"] = benchmark::Counter(records, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes_per_block"] = static_cast<double>(bytes);
  state.counters["records_per_block"] = records;
}

// A rank: the block's totals, from its records, as message bytes.
void BM_RankTotalsAndMessage(benchmark::State& state) {
  const PaperSweep& sweep = paper_sweep();
  if (!sweep.error.empty()) {
    state.SkipWithError(sweep.error.c_str());
    return;
  }
  const OwnedRunBlock& block = block_of(static_cast<std::uint64_t>(state.range(0)));
  std::size_t bytes = 0;
  for (auto _ : state) {
    BlockMessage message{1, 1, FinishedBlock{block.first_run, block.runs, {}}};
    message.block.totals.resize(block.cells);
    add_block_totals(*sweep.loaded->experiment, block.view(), message.block.totals);
    const std::vector<std::byte> encoded = encode(message);
    bytes = encoded.size();
    benchmark::DoNotOptimize(encoded.data());
  }
  set_counters(state, block, bytes);
}
BENCHMARK(BM_RankTotalsAndMessage)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

// A rank with records "all": the block's shard in the journal (HDF5, fsync, rename), in a
// temporary directory.
void BM_RankWritesShard(benchmark::State& state) {
  const PaperSweep& sweep = paper_sweep();
  if (!sweep.error.empty()) {
    state.SkipWithError(sweep.error.c_str());
    return;
  }
  const OwnedRunBlock& block = block_of(static_cast<std::uint64_t>(state.range(0)));
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("hazsim-shard-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  const std::string key = sweep_inputs_key(*sweep.loaded->experiment);
  for (auto _ : state) {
    write_block_shard(directory, key, *sweep.loaded->experiment, block.view(), 0);
  }
  std::filesystem::remove_all(directory);
  set_counters(state, block, 0);
}
BENCHMARK(BM_RankWritesShard)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Rank 0: decode a block's message and hand the block off (no sink here: with records "all" the
// journal then only checks that the shard is there). The same work for a block of 10 runs as for
// one of 1000: no record reaches rank 0.
void BM_RankZeroHandOff(benchmark::State& state) {
  const PaperSweep& sweep = paper_sweep();
  if (!sweep.error.empty()) {
    state.SkipWithError(sweep.error.c_str());
    return;
  }
  const OwnedRunBlock& block = block_of(static_cast<std::uint64_t>(state.range(0)));
  const std::vector<std::byte> bytes = encode(BlockMessage{1, 1, FinishedBlock{block.first_run, block.runs, block.block_totals}});
  SweepOptions options;
  options.block_runs = block.runs;
  options.end_run = block.runs; // one block
  for (auto _ : state) {
    BlockScheduler scheduler(*sweep.loaded->experiment, options, 2);
    benchmark::DoNotOptimize(scheduler.take(false)); // the one block, out
    BlockMessage message = decode_block(bytes);
    scheduler.deliver(std::move(message.block));
    benchmark::DoNotOptimize(scheduler.settled());
  }
  set_counters(state, block, bytes.size());
}
BENCHMARK(BM_RankZeroHandOff)->Arg(10)->Arg(1000)->Unit(benchmark::kMicrosecond);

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
