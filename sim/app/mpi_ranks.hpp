#pragma once
// This process as a rank of an MPI job, for the commands (docs/mpi.md). main() joins the job
// before it parses the command line, when an MPI launcher started more than one rank; every rank
// parses the same command line, rank 0 runs the command and prints, and the other ranks only
// simulate the blocks rank 0 sends them (`hazsim sweep` and `hazsim study`; the other commands
// refuse to run as several ranks).

#include "hazsim/distributed/mpi_sweep_runner.hpp" // declarations only: no MPI header

#include <memory>
#include <string_view>

namespace hazsim::cli {

//! Joins the MPI job when this process is one of several ranks (and refuses, with one line and
//! exit status 2 from main, a job this build cannot join or a command that does not run across
//! ranks). Lives in main() for the whole run.
class MpiRanks {
public:
  MpiRanks(int& argc, char**& argv);
  ~MpiRanks();
  MpiRanks(const MpiRanks&) = delete;
  MpiRanks& operator=(const MpiRanks&) = delete;
};

//! The job this process is a rank of, or nullptr when it runs alone.
MpiJob* mpi_job();
//! Whether this process is a rank other than 0, which prints nothing and serves rank 0.
bool quiet_rank();

//! On rank 0 of a job, the runner that spreads a command's sweeps over the job's ranks; nullptr when
//! this process runs alone.
std::unique_ptr<SweepRunner> job_sweep_runner();
//! On a rank other than 0: simulates the blocks rank 0 sends, each with the experiment `resolve`
//! gives for it, until rank 0 ends the job (serve_blocks, with the signals' stop_requested).
void serve_rank_zero(const SweepResolver& resolve);

} // namespace hazsim::cli
