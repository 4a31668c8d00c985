#pragma once
//! \file sweep.hpp
//! The parallel Monte Carlo engine: every run of every cell of an experiment. OpenMP threads take
//! runs one at a time in increasing order, with no barrier at block ends; each samples a run's
//! world once and simulates it in every cell, so all cells of run r share one world. Records and
//! the planners' per-run metrics are handed to a sink block by block, in run order, by one thread
//! at a time (HDF5 is not thread-safe); per-cell totals are integer counts and exact sums
//! (ExactSum), which no order or grouping of the additions changes. Results are therefore
//! bit-identical for any number of threads, and for any number of MPI ranks adding blocks' totals
//! in any order, and memory is
//! O(2 blocks · (cells + metrics) + threads · |V|) however many runs there are (the block being
//! handed off and the next).

#include "hazsim/engine/mission.hpp"
#include "hazsim/core/exact_sum.hpp"
#include "hazsim/core/stats.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <vector>

namespace hazsim {

class Experiment;
class PlannerRegistry;

//! Totals of one cell.
struct CellTotals {
  std::uint64_t runs = 0;
  std::uint64_t successes = 0;
  std::uint64_t hazard = 0;
  std::uint64_t step_cap = 0;
  std::uint64_t stranded = 0;
  std::uint64_t steps = 0;   //!< summed over runs
  std::uint64_t replans = 0; //!< summed over runs
  ExactSum time;             //!< summed over runs exactly; time.value() is the sum rounded once
  ExactSum path_length;      //!< summed over runs exactly
  PairedCounts versus_baseline; //!< against Experiment::baseline_cell (all zero without one)
  std::uint64_t trapped = 0;    //!< every way out had closed (only a scenario with closures)
  PairedCounts versus_compared; //!< against Experiment::compared_cell (all zero without one)

  //! Adds the totals of other runs (another block's): the same as adding their records one by
  //! one, in any order, for every field is an integer count or an exact sum.
  CellTotals& operator+=(const CellTotals& other);
  bool operator==(const CellTotals&) const = default;
};

//! A block of consecutive runs: records[(run − first_run) · cells + cell].
struct RunBlock {
  std::uint64_t first_run = 0;
  std::uint64_t runs = 0;
  std::size_t cells = 0;
  std::span<const MissionRecord> records;
  std::span<const VertexIndex> starts; //!< per run of the block
  std::span<const CellTotals> totals;  //!< per cell, over runs 0 .. first_run + runs − 1 (cumulative)
  //! The planners' per-run metrics, one MetricRow (metric_row.hpp) per run:
  //! metrics[(run − first_run) · width + offset[cell] + k]; empty when no planner declares any.
  std::span<const double> metrics = {};
  std::span<const CellTotals> block_totals = {}; //!< per cell, over this block's runs alone
  //! The block's records, starts and metrics are not in these spans: whoever simulated it kept
  //! them itself (an MPI rank writes them to the journal's shard of the block, block_shard.hpp,
  //! and sends rank 0 only `block_totals`).
  bool records_elsewhere = false;
};

//! Receives the records, block after block in run order (from one thread at a time).
class SweepSink {
public:
  virtual ~SweepSink() = default;
  virtual void write_block(const RunBlock& block) = 0;
};

struct SweepProgress {
  std::uint64_t runs_done = 0;
  std::uint64_t runs_total = 0;
  double seconds = 0;
};

struct SweepOptions {
  std::uint64_t block_runs = 0; //!< runs per block; 0: about 1/20 of the runs, at most 2¹⁵
  SweepSink* sink = nullptr;    //!< optional
  std::function<void(const SweepProgress&)> progress; //!< optional, called after every block
  //! Resuming: runs 0 .. first_run − 1 are done and `initial_totals` are their totals, exactly as
  //! an earlier sweep had them after that run (so the result is bit-identical to an unbroken one).
  std::uint64_t first_run = 0;
  std::vector<CellTotals> initial_totals; //!< empty: all zero (required when first_run > 0)
  //! Stop before this run (0: the scenario's runs): a part of a sweep, as an MPI rank simulates
  //! one block of it. The totals then add runs first_run .. end_run − 1 to `initial_totals`.
  std::uint64_t end_run = 0;
  //! Polled after every block; when it reads true the sweep stops there (a consistent state:
  //! every finished block is with the sink) and the outcome says it was interrupted.
  const std::atomic<bool>* stop_requested = nullptr;
  //! Polled before every run; when it reads true the sweep stops at once, dropping the block in
  //! progress (every block handed off before is whole), and the outcome says it was interrupted.
  //! For a rank of an MPI job, which must answer a stop within the second mpirun gives it.
  const std::atomic<bool>* abandon_requested = nullptr;
  //! The cells the first block simulates (empty: cell_stopping.hpp decides from `initial_totals`):
  //! a rank of an MPI job is told them with its block, whose totals before it it does not have.
  std::vector<std::uint8_t> running = {};
  //! For a runner that spreads the blocks over MPI ranks: the journal's directory, where each rank
  //! writes the records of the blocks it simulates itself (records "all"); empty: the records are
  //! not kept. run_sweep ignores it: its blocks carry their records to the sink.
  std::filesystem::path shard_directory = {};
};

struct SweepOutcome {
  std::vector<CellTotals> totals; //!< over runs 0 .. runs_done − 1
  std::uint64_t runs_done = 0;    //!< including the runs of an earlier, resumed sweep
  bool interrupted = false;       //!< stopped on request before the last run
  std::uint64_t missions = 0;     //!< in totals
  std::uint64_t replans = 0;      //!< in totals
  std::uint64_t missions_simulated = 0; //!< by this call (not restored from a checkpoint)
  double seconds = 0; //!< wall time of the simulation (not of loading)
  int threads = 1; //!< that simulated (over every rank of an MPI job)
  int ranks = 1;   //!< MPI ranks that shared the runs (1: this process alone)
  std::uint64_t blocks = 0; //!< handed off by this call
  //! An MPI job: rank 0's CPU time outside its own share of the simulation — answering messages
  //! and the hand-off (totals, journal, progress), not its polling between messages — in
  //! seconds; 0 on one process.
  double coordination_cpu_seconds = 0;
};

//! Runs the sweep (or its remainder from options.first_run). An exception in any mission (e.g. a PlannerError) stops it and is rethrown
//! (the one of the lowest run, so the same error is reported whatever the threads).
SweepOutcome run_sweep(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options = {});

//! The block size run_sweep uses for `runs` runs when asked for `requested` (0 = auto).
std::uint64_t sweep_block_runs(std::uint64_t runs, std::uint64_t requested);

} // namespace hazsim
