#pragma once
//! \file version.hpp
//! What this hazsim is: its version, the git revision it was built from and how it was built.

#include <string>
#include <string_view>

namespace hazsim {

struct BuildInfo {
  std::string_view version;      //!< project version, e.g. "0.1.0"
  std::string_view git_revision; //!< `git describe --always --dirty` at build time, or "unknown"
  std::string_view build_type;   //!< CMake build type
  std::string_view compiler;     //!< compiler id and version
  bool openmp = false;           //!< built with OpenMP threads
  bool mpi = false;              //!< built with MPI (`hazsim sweep` under mpirun)
};

const BuildInfo& build_info();

//! Threads an OpenMP region would use now (1 without OpenMP).
int available_threads();

//! The text of `hazsim --version`.
std::string version_text();

} // namespace hazsim
