#include "hazsim/distributed/block_simulation.hpp"

#include "hazsim/results/block_shard.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <stdexcept>

namespace hazsim {

namespace {

// Keeps the one block the partial sweep hands off.
class KeepBlock final : public SweepSink {
public:
  void write_block(const RunBlock& block) override {
    kept = OwnedRunBlock::copy_of(block);
    kept.totals.clear(); // the partial sweep's cumulative totals are block_totals: kept once
  }
  OwnedRunBlock kept;
};

} // namespace

std::optional<OwnedRunBlock> simulate_block_unless(const Experiment& experiment, const PlannerRegistry& registry,
                                                   std::uint64_t first_run, std::uint64_t runs,
                                                   const std::atomic<bool>* abandon,
                                                   std::span<const std::uint8_t> running) {
  KeepBlock keep;
  SweepOptions options;
  options.first_run = first_run;
  options.end_run = first_run + runs;
  options.block_runs = runs;
  options.initial_totals.resize(experiment.cells().size());
  options.sink = &keep;
  options.abandon_requested = abandon;
  options.running.assign(running.begin(), running.end());
  if (run_sweep(experiment, registry, options).interrupted) {
    return std::nullopt;
  }
  if (keep.kept.runs != runs) {
    throw std::logic_error("simulate_block: the partial sweep did not hand off its one block");
  }
  return std::move(keep.kept);
}

OwnedRunBlock simulate_block(const Experiment& experiment, const PlannerRegistry& registry, std::uint64_t first_run,
                             std::uint64_t runs, std::span<const std::uint8_t> running) {
  return *simulate_block_unless(experiment, registry, first_run, runs, nullptr, running);
}

std::optional<FinishedBlock> simulate_and_keep_block(const Experiment& experiment, const PlannerRegistry& registry,
                                                     const BlockRange& range, const std::filesystem::path& shard_directory,
                                                     const std::string& inputs_key, const std::atomic<bool>* abandon) {
  std::optional<OwnedRunBlock> block =
      simulate_block_unless(experiment, registry, range.first_run, range.runs, abandon, range.running);
  if (!block) {
    return std::nullopt;
  }
  if (!shard_directory.empty()) {
    write_block_shard(shard_directory, inputs_key, experiment, block->view(), range.index);
  }
  return FinishedBlock{block->first_run, block->runs, std::move(block->block_totals)};
}

} // namespace hazsim
