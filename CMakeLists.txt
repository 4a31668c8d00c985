cmake_minimum_required(VERSION 3.25)
project(hazsim VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compiler

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The build tree's programs find their libraries relative to themselves ($ORIGIN), so a copied or
# moved checkout runs its own library, which finds its own checkout (sim/src/core/paths.cpp).
set(CMAKE_BUILD_RPATH_USE_ORIGIN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HAZSIM_OPENMP "Run Monte Carlo runs and model fits on OpenMP threads" ON)
option(HAZSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HAZSIM_BUILD_BENCHMARKS "Build the benchmarks (make bench)" ON)
option(HAZSIM_PYTHON_MODULE "Build the Python module `hazsim` (pybind11) into build/python" ON)
set(HAZSIM_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python with Debian's h5py/matplotlib/numpy/pandas (a pyenv python3 on PATH lacks them): the tests' and the module's")

include(GNUInstallDirs)
include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)

add_subdirectory(sim)
add_subdirectory(python)
if(HAZSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HAZSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(HAZSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
