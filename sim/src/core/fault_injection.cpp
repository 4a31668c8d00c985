#include "hazsim/core/fault_injection.hpp"

#include "hazsim/core/stop_on_signals.hpp"

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

namespace hazsim {

namespace {

bool names_this_point(const char* variable, std::string_view point, std::uint64_t index) {
  // Read at every call (a few per block): no global state, and the cost is nil beside a block.
  const char* wanted = std::getenv(variable);
  return wanted != nullptr && fmt::format("{}:{}", point, index) == wanted;
}

// Written under another name and renamed, so a test never reads it half written.
void announce_pause(std::string_view point, std::uint64_t index) {
  const char* file = std::getenv("HAZSIM_TEST_PAUSED_FILE");
  if (file == nullptr) {
    std::fputs("hazsim: HAZSIM_TEST_PAUSE_AT is set without HAZSIM_TEST_PAUSED_FILE\n", stderr);
    std::abort();
  }
  const std::filesystem::path ready(file);
  const std::filesystem::path temporary = ready.string() + ".tmp";
  std::ofstream(temporary) << fmt::format("{}:{} pid {}\n", point, index, ::getpid());
  std::filesystem::rename(temporary, ready);
}

} // namespace

bool fault_points_requested() {
  return std::getenv("HAZSIM_TEST_KILL_AT") != nullptr || std::getenv("HAZSIM_TEST_PAUSE_AT") != nullptr;
}

void reach_fault_point(std::string_view point, std::uint64_t index) {
  if (names_this_point("HAZSIM_TEST_KILL_AT", point, index)) {
    ::kill(::getpid(), SIGKILL);
  }
  if (names_this_point("HAZSIM_TEST_PAUSE_AT", point, index)) {
    announce_pause(point, index);
    // Polled, not waited on: a signal handler can only set an atomic. The wait ends on the
    // signal, not on a time; the bound only keeps a broken test from hanging forever.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::minutes(10);
    while (!stop_requested.load()) {
      if (std::chrono::steady_clock::now() > give_up) {
        std::fputs("hazsim: paused at a test fault point for ten minutes and no signal came\n", stderr);
        std::abort();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
}

} // namespace hazsim
