# The second example planner of docs/writing-a-planner.md, built like the first (see
# examples/greedy_planner/CMakeLists.txt) against the installed library:
#   cmake -S examples/lookahead_planner -B build-lookahead -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-lookahead
cmake_minimum_required(VERSION 3.25)
project(lookahead_planner LANGUAGES CXX)

find_package(hazsim 0.1 REQUIRED)

add_library(lookahead_planner MODULE lookahead_planner.cpp)
target_link_libraries(lookahead_planner PRIVATE hazsim::hazsim)
