#pragma once
//! \file mpi_sweep_runner.hpp
//! A sweep spread over the ranks of an MPI job (docs/mpi.md). On rank 0, MpiSweepRunner is the
//! SweepRunner of the resumable sweep: rank 0 keeps the journal and the results as it does alone,
//! and its blocks are simulated by every rank — rank 0 included, on a thread of its own while its
//! main thread answers messages. Blocks go to whichever rank is free (block_scheduler.hpp) and are
//! handed off in run order, so results.h5, summary.csv and study.csv are the same bytes for any
//! number of ranks, and a journal left by a job of N ranks is resumed by a job of any other N (or
//! by one process). The other ranks run serve_blocks until rank 0 ends the job.
//!
//! Built only when CMake finds MPI (HAZSIM_HAVE_MPI).

#include "hazsim/distributed/mpi_job.hpp"
#include "hazsim/engine/sweep_runner.hpp"

#include <atomic>
#include <filesystem>
#include <functional>

namespace hazsim {

class MpiSweepRunner final : public SweepRunner {
public:
  //! On rank 0 of `job`.
  explicit MpiSweepRunner(const MpiJob& job);
  //! As run_sweep. A rank's failure is rethrown as its kind of error, naming the rank ("rank 2:
  //! …"); the lowest failed block's, as run_sweep reports the lowest failed run's.
  SweepOutcome run(const Experiment& experiment, const PlannerRegistry& registry, const SweepOptions& options) override;

private:
  const MpiJob& job_;
  std::uint64_t sweeps_ = 0; // numbers this job's sweeps (one per member of a study)
};

//! The experiment a task names, as a rank other than 0 has loaded it (the CLI loads it from the
//! same command line and the scenario file rank 0 names), and the registry its planners come from.
struct ResolvedSweep {
  const Experiment& experiment;
  const PlannerRegistry& registry;
};
using SweepResolver = std::function<ResolvedSweep(const std::filesystem::path& scenario_file)>;

//! On a rank other than 0: simulates every block rank 0 sends, until rank 0 ends the job. A
//! failure (loading the experiment, inputs that differ from rank 0's, a planner's error) goes back
//! to rank 0 as a failure message; a stop request on this rank (`stop_requested`, set by SIGINT or
//! SIGTERM) is passed on to rank 0, which stops the job between blocks.
void serve_blocks(const MpiJob& job, const SweepResolver& resolve, const std::atomic<bool>* stop_requested);

} // namespace hazsim
