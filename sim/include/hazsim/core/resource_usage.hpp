#pragma once
//! \file resource_usage.hpp
//! What the process has used, for the sweep's report and the benchmarks.

#include <cstdint>

namespace hazsim {

//! The peak resident set size of this process so far, in bytes (getrusage).
std::uint64_t peak_memory_bytes();

//! The CPU time the calling thread has used, in seconds (CLOCK_THREAD_CPUTIME_ID).
double thread_cpu_seconds();

} // namespace hazsim
