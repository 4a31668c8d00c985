#pragma once
//! \file sweep_runner.hpp
//! Who simulates the runs of a sweep. The resumable sweep (results/resumable_sweep.hpp) owns the
//! journal and the results; it hands the simulation to a SweepRunner with run_sweep's contract:
//! blocks to the sink in run order, cumulative totals, progress, a stop request honoured between
//! blocks, the failure of the lowest run rethrown. The default is this process's OpenMP threads
//! (run_sweep); the MPI runner (distributed/mpi_sweep_runner.hpp) spreads the blocks over the
//! ranks of a job and gives the same bytes.

#include "hazsim/engine/sweep.hpp"

namespace hazsim {

class SweepRunner {
public:
  virtual ~SweepRunner() = default;
  //! As run_sweep(experiment, registry, options).
  virtual SweepOutcome run(const Experiment& experiment, const PlannerRegistry& registry,
                           const SweepOptions& options) = 0;
};

//! run_sweep, on this process's threads.
class LocalSweepRunner final : public SweepRunner {
public:
  SweepOutcome run(const Experiment& experiment, const PlannerRegistry& registry,
                   const SweepOptions& options) override {
    return run_sweep(experiment, registry, options);
  }
};

} // namespace hazsim
