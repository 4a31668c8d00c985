# A planner written outside hazsim's source tree, built against the installed library:
#   cmake --install <hazsim build> --prefix <prefix>
#   cmake -S examples/greedy_planner -B build-greedy -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-greedy
#   <prefix>/bin/hazsim sweep examples/greedy_planner/school.toml --plugin build-greedy/libgreedy_planner.so
cmake_minimum_required(VERSION 3.25)
project(greedy_planner LANGUAGES C CXX) # C: hazsim's config finds HDF5, which probes with a C compiler

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hazsim 0.1 REQUIRED)

# A MODULE library: loaded with dlopen by `hazsim … --plugin`, never linked against.
add_library(greedy_planner MODULE greedy_planner.cpp)
target_link_libraries(greedy_planner PRIVATE hazsim::hazsim)
