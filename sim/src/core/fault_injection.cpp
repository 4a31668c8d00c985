#include "hazsim/core/fault_injection.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <unistd.h>

namespace hazsim {

void crash_at_kill_point(std::string_view point, std::uint64_t index) {
  // Read at every call (a few per block): no global state, and the cost is nil beside a block.
  const char* wanted = std::getenv("HAZSIM_TEST_KILL_AT");
  if (wanted != nullptr && fmt::format("{}:{}", point, index) == wanted) {
    ::kill(::getpid(), SIGKILL);
  }
}

} // namespace hazsim
