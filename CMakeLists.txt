cmake_minimum_required(VERSION 3.25)
project(hazsim VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compiler

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HAZSIM_OPENMP "Run Monte Carlo runs and model fits on OpenMP threads" ON)
option(HAZSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HAZSIM_BUILD_BENCHMARKS "Build the benchmarks (make bench)" ON)

include(GNUInstallDirs)
include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)

add_subdirectory(sim)
if(HAZSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HAZSIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
