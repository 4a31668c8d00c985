#pragma once
//! \file mpi_launch.hpp
//! Whether this process was started as one of several ranks by an MPI launcher (mpirun, mpiexec,
//! srun): read from the environment the launchers set, without MPI, so that a build without MPI
//! can refuse a job instead of running the same sweep once per rank.

#include <optional>

namespace hazsim {

//! The number of ranks the launcher started, when the environment says (OpenMPI's
//! OMPI_COMM_WORLD_SIZE, PMI's PMI_SIZE, PMIx's PMIX_SIZE); nothing when this process was not
//! started by an MPI launcher.
std::optional<int> mpi_launch_size();

} // namespace hazsim
