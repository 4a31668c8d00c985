# `make bench`: Google Benchmark programs. Timings are reported, never asserted.
find_package(benchmark REQUIRED)
file(GLOB HAZSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(hazsim_bench ${HAZSIM_BENCH_SOURCES})
target_link_libraries(hazsim_bench PRIVATE libhazsim hazsim_warnings benchmark::benchmark_main fmt::fmt)
