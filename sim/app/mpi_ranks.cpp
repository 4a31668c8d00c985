#include "mpi_ranks.hpp"

#include "commands.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/stop_on_signals.hpp"
#include "hazsim/distributed/mpi_launch.hpp"
#include "hazsim/distributed/mpi_job.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace hazsim::cli {
namespace {

#ifdef HAZSIM_HAVE_MPI
std::unique_ptr<MpiJob> the_job;
#endif
bool quiet = false;

// The subcommand: hazsim takes no global option before it but --help and --version.
std::string_view subcommand_of(int argc, char** argv) { return argc > 1 ? std::string_view(argv[1]) : ""; }

#ifdef HAZSIM_HAVE_MPI
bool runs_across_ranks(std::string_view command) { return command == "sweep" || command == "study"; }
#endif

// Rank 0 alone says why the job stops; every rank then exits with status 2.
[[noreturn]] void refuse(bool rank_zero, const std::string& why) {
  if (rank_zero) {
    fmt::print(stderr, "hazsim: error: {}\n", why);
  }
  throw CommandExit{kExitBadInput};
}

} // namespace

MpiRanks::MpiRanks(int& argc, char**& argv) {
  const std::optional<int> launched = mpi_launch_size();
  if (!launched || *launched < 2) {
    return; // alone (or a job of one rank: exactly a process alone)
  }
  const std::string_view command = subcommand_of(argc, argv);
#ifdef HAZSIM_HAVE_MPI
  the_job = std::make_unique<MpiJob>(argc, argv);
  quiet = the_job->rank() != 0;
  if (quiet) {
    // The other ranks print nothing: rank 0 reports for the job, their failures included.
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::close(null);
    }
  }
  const bool no_command = command.empty() || command == "--help" || command == "-h" || command == "--version";
  if (!runs_across_ranks(command) && !no_command) {
    refuse(!quiet, fmt::format("`hazsim {}` does not run across MPI ranks (only `hazsim sweep` and `hazsim study` "
                               "do): run it without mpirun, or with -np 1",
                               command));
  }
#else
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  refuse(rank == nullptr || std::strcmp(rank, "0") == 0,
         fmt::format("this hazsim was built without MPI, so it cannot share `hazsim {}` among the {} ranks it was "
                     "started as: install libopenmpi-dev and rebuild (make build), or run it without mpirun",
                     command, *launched));
#endif
}

MpiRanks::~MpiRanks() {
#ifdef HAZSIM_HAVE_MPI
  the_job.reset();
#endif
}

MpiJob* mpi_job() {
#ifdef HAZSIM_HAVE_MPI
  return the_job.get();
#else
  return nullptr;
#endif
}

bool quiet_rank() { return quiet; }

std::unique_ptr<SweepRunner> job_sweep_runner() {
#ifdef HAZSIM_HAVE_MPI
  if (the_job && the_job->rank() == 0) {
    return std::make_unique<MpiSweepRunner>(*the_job);
  }
#endif
  return nullptr;
}

void serve_rank_zero(const SweepResolver& resolve) {
#ifdef HAZSIM_HAVE_MPI
  serve_blocks(*the_job, resolve, &stop_requested);
#else
  (void)resolve;
  throw std::logic_error("serve_rank_zero: this hazsim has no MPI, so it is never a rank other than 0");
#endif
}

} // namespace hazsim::cli
