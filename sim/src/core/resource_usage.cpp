#include "hazsim/core/resource_usage.hpp"

#include <sys/resource.h>

namespace hazsim {

std::uint64_t peak_memory_bytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024; // Linux reports KiB
}

} // namespace hazsim
