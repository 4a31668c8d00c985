#pragma once
//! \file resumable_sweep.hpp
//! A sweep that survives crashes, in the one order that makes it safe: open (or check and
//! continue) the journal in the output directory, run the remaining blocks into it, then write
//! `results.h5` from the journal's blocks and the summaries, and only then remove the journal.
//! After a crash at any point, the same call with `resume` continues from the last saved block and
//! gives bit-identical results. With `reuse`, a finished sweep already in the directory that was
//! made from the same inputs is returned as it is, without simulating anything. The CLI
//! (`hazsim sweep`), the Python bindings and MPI all call this.

#include "hazsim/engine/sweep.hpp"
#include "hazsim/engine/sweep_runner.hpp"
#include "hazsim/results/sweep_summary.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace hazsim {

//! What to do with a directory that already holds an interrupted sweep.
enum class JournalPolicy {
  fresh,   //!< start a sweep; refuse (UsageError) when the directory holds an interrupted one
  resume,  //!< continue the interrupted sweep; refuse when there is none or it is another sweep's
  restart, //!< discard an interrupted sweep, if any, and start afresh
};

struct ResumableSweepOptions {
  std::filesystem::path directory; //!< where the journal, results.h5, summary.csv and summary.md go
  JournalPolicy policy = JournalPolicy::fresh;
  //! Return the results already in the directory, without simulating, when `results.h5` there is
  //! from a finished sweep (no journal beside it) of the same inputs: its `@provenance_inputs_key`
  //! equals sweep_inputs_key(experiment) and its runs and records mode are the experiment's.
  //! Otherwise the sweep runs as `policy` says. summary.csv and .md are kept as they are (written
  //! when missing).
  bool reuse = false;
  //! Runs per block; 0: the journal's when resuming, else about 1/20 of the runs (sweep_block_runs).
  std::uint64_t block_runs = 0;
  std::function<void(const SweepProgress&)> progress; //!< optional, after every block
  //! Called once before the first block when a sweep is resumed, with the runs already done.
  std::function<void(std::uint64_t)> resuming;
  //! With `reuse`: called once before the sweep runs when the directory's results cannot be
  //! reused, with why (a clause such as "it holds no results.h5").
  std::function<void(const std::string&)> not_reusing;
  //! Polled between blocks; when it reads true the sweep stops with every finished block saved.
  const std::atomic<bool>* stop_requested = nullptr;
  //! Who simulates the runs; nullptr: this process's threads (run_sweep). The MPI runner spreads
  //! them over a job's ranks (distributed/mpi_sweep_runner.hpp); the journal and the results are
  //! this process's either way.
  SweepRunner* runner = nullptr;
};

struct ResumableSweepOutcome {
  SweepOutcome sweep;
  std::uint64_t resumed_at = 0;   //!< runs restored from the journal (0 for a fresh sweep)
  std::vector<CellSummary> cells; //!< empty when interrupted
  bool reused = false;            //!< the directory's finished results were returned (nothing simulated)
  bool interrupted() const { return sweep.interrupted; }
  std::filesystem::path journal;  //!< `<directory>/sweep.journal`: kept when interrupted
  std::filesystem::path results, summary_csv, summary_md; //!< set when complete
  std::filesystem::path comparisons_csv; //!< set when complete and the scenario has comparisons
};

//! Runs (or continues) the sweep of `experiment` in `options.directory`. Refusals — nothing to
//! resume, another sweep's journal, an interrupted sweep in the way — are UsageErrors saying what
//! to do. A failure before the first block leaves no journal; after it, the saved blocks are kept.
ResumableSweepOutcome run_resumable_sweep(const Experiment& experiment, const PlannerRegistry& registry,
                                          const ResumableSweepOptions& options);

} // namespace hazsim
