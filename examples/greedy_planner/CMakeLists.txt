# A planner written outside hazsim's source tree, built against the installed library:
#   cmake --install <hazsim build> --prefix <prefix>
#   cmake -S examples/greedy_planner -B build-greedy -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-greedy
#   <prefix>/bin/hazsim sweep examples/greedy_planner/school.toml --plugin build-greedy/libgreedy_planner.so
# It needs only CMake and a C++ compiler: the installed package is the plug-in API, whose headers
# use the standard library alone. Without CMake, see hazsim.pc in docs/writing-a-planner.md.
cmake_minimum_required(VERSION 3.25)
project(greedy_planner LANGUAGES CXX)

find_package(hazsim 0.1 REQUIRED)

# A MODULE library: loaded with dlopen by `hazsim … --plugin`, never linked against.
# hazsim::hazsim brings the include directory, C++20 and libhazsim.so, nothing else.
add_library(greedy_planner MODULE greedy_planner.cpp)
target_link_libraries(greedy_planner PRIVATE hazsim::hazsim)
