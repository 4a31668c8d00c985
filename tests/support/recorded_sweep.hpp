#pragma once
//! \file recorded_sweep.hpp
//! A sweep run on a given number of threads with every record kept in memory, in run order: for
//! the tests that compare the runs of two sweeps (threads, resumes) or look at which runs a cell
//! simulated, and the totals a resume starts from.

#include "hazsim/engine/block_totals.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/session/thread_count.hpp"

#include <cstdint>
#include <vector>

namespace hazsim::testing {

class KeepRecords final : public SweepSink {
public:
  void write_block(const RunBlock& block) override {
    records.insert(records.end(), block.records.begin(), block.records.end());
  }
  std::vector<MissionRecord> records; //!< [run · cells + cell]
};

struct RecordedSweep {
  SweepOutcome outcome;
  std::vector<MissionRecord> records; //!< [run · cells + cell], from the first run swept
};

//! The sweep on `threads` threads in blocks of `block_runs`, from `first_run` with the totals
//! before it (a resume) when given.
inline RecordedSweep recorded_sweep(const Experiment& experiment, const PlannerRegistry& registry, int threads,
                                    std::uint64_t block_runs, std::uint64_t first_run = 0,
                                    std::vector<CellTotals> totals = {}) {
  const ScopedThreadCount scoped(threads);
  KeepRecords sink;
  SweepOptions options;
  options.sink = &sink;
  options.block_runs = block_runs;
  options.first_run = first_run;
  options.initial_totals = std::move(totals);
  SweepOutcome outcome = run_sweep(experiment, registry, options);
  return {std::move(outcome), std::move(sink.records)};
}

//! The totals after the first `runs` runs of `swept` (a sweep from run 0), as a journal keeps
//! them for a resume: the sweep's own add_block_totals over those records.
inline std::vector<CellTotals> totals_after(const Experiment& experiment, const RecordedSweep& swept,
                                            std::uint64_t runs) {
  const std::size_t cells = swept.outcome.totals.size();
  std::vector<CellTotals> totals(cells);
  const RunBlock block{0, runs, cells, std::span<const MissionRecord>(swept.records.data(), runs * cells), {}, {}};
  add_block_totals(experiment, block, totals);
  return totals;
}

} // namespace hazsim::testing
