# Every dependency is a Debian package installed by tools/setup.sh; none is vendored.
find_package(Threads REQUIRED) # std::thread: the sweep journal's writer (results/write_behind_sink)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# SQLite's C API: `hazsim export --format sqlite` (results/export_sqlite.hpp).
find_package(SQLite3 REQUIRED)
# Boost (header-only): Boost.Math's Brent minimiser for the surrogate CNN's temperature and the
# exact binomial tail of McNemar's test.
find_package(Boost 1.74 REQUIRED)
if(HAZSIM_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()

# Random123 is header-only and ships no CMake package.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
add_library(Random123::Random123 INTERFACE IMPORTED)
target_include_directories(Random123::Random123 INTERFACE ${RANDOM123_INCLUDE_DIR})

# libsvm and liblinear ship neither CMake packages nor pkg-config files.
find_path(LIBSVM_INCLUDE_DIR libsvm/svm.h REQUIRED)
find_library(LIBSVM_LIBRARY svm REQUIRED)
add_library(libsvm::libsvm UNKNOWN IMPORTED)
set_target_properties(libsvm::libsvm PROPERTIES IMPORTED_LOCATION ${LIBSVM_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${LIBSVM_INCLUDE_DIR})
find_path(LIBLINEAR_INCLUDE_DIR linear.h REQUIRED)
find_library(LIBLINEAR_LIBRARY linear REQUIRED)
add_library(liblinear::liblinear UNKNOWN IMPORTED)
set_target_properties(liblinear::liblinear PROPERTIES IMPORTED_LOCATION ${LIBLINEAR_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${LIBLINEAR_INCLUDE_DIR})

# MPI (OpenMPI from Debian): `mpirun -np N hazsim sweep|study` spreads a sweep's blocks over the
# ranks of a job (sim/src/distributed, docs/mpi.md). Optional: without it hazsim runs on one process
# and refuses to be started as several ranks. Not under sanitizers: OpenMPI's own allocations and
# threads would drown their reports.
set(HAZSIM_MPI AUTO CACHE STRING "Sweeps across MPI ranks: AUTO (when MPI is found), ON (required) or OFF")
set_property(CACHE HAZSIM_MPI PROPERTY STRINGS AUTO ON OFF)
set(HAZSIM_HAVE_MPI OFF)
if(HAZSIM_MPI STREQUAL "ON" OR (HAZSIM_MPI STREQUAL "AUTO" AND NOT HAZSIM_SANITIZE))
  if(HAZSIM_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(HAZSIM_HAVE_MPI ON)
    message(STATUS "hazsim: MPI ${MPI_CXX_VERSION} found (${MPIEXEC_EXECUTABLE}): sweeps and studies run across ranks")
  else()
    message(STATUS "hazsim: no MPI found: sweeps run on one process (install libopenmpi-dev for MPI)")
  endif()
endif()
