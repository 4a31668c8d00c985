#include "hazsim/core/version.hpp"

#include <fmt/format.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace generated {
extern const char* const kGitRevision; // written by cmake/git_revision.cmake at build time
}

const BuildInfo& build_info() {
  static const BuildInfo info{
      HAZSIM_VERSION, generated::kGitRevision, HAZSIM_BUILD_TYPE, HAZSIM_COMPILER,
#ifdef _OPENMP
      true,
#else
      false,
#endif
#ifdef HAZSIM_HAVE_MPI // defined for the whole library when the build found MPI (sim/CMakeLists.txt)
      true};
#else
      false};
#endif
  return info;
}

int available_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

std::string version_text() {
  const BuildInfo& info = build_info();
  return fmt::format("hazsim {}\ngit revision: {}\nbuild: {}, {}\nOpenMP: {} ({} threads)\nMPI: {}\n",
                     info.version, info.git_revision, info.build_type, info.compiler,
                     info.openmp ? "on" : "off", available_threads(), info.mpi ? "on" : "off");
}

} // namespace hazsim
