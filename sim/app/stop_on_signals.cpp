#include "stop_on_signals.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/file_io.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace hazsim::cli {

// A signal handler may touch nothing but lock-free atomics of static storage.
std::atomic<bool> stop_requested{false};
std::atomic<int> stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

namespace {

extern "C" void request_stop(int signal) {
  stop_signal.store(signal);
  stop_requested.store(true);
}

std::string shell_quoted(const std::string& word) {
  const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_./=:@%+,-").find(c) != std::string_view::npos;
  });
  if (plain) {
    return word;
  }
  std::string quoted = "'";
  for (char c : word) {
    if (c == '\'') {
      quoted += "'\\''"; // close the quote, an escaped quote, reopen
    } else {
      quoted.push_back(c);
    }
  }
  return quoted + "'";
}

} // namespace

StopOnSignals::StopOnSignals() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, &previous_interrupt_);
  sigaction(SIGTERM, &action, &previous_terminate_);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &previous_interrupt_, nullptr);
  sigaction(SIGTERM, &previous_terminate_, nullptr);
}

std::string this_command_line(std::initializer_list<std::string_view> drop, std::string_view append) {
  std::string command = "cd " + shell_quoted(std::filesystem::current_path().string()) + " &&";
  std::string arguments;
  try {
    arguments = read_file("/proc/self/cmdline");
  } catch (const InputError&) {
    return append.empty() ? std::string("the same command") : "the same command with " + std::string(append);
  }
  std::size_t begin = 0;
  while (begin < arguments.size()) {
    const std::size_t end = arguments.find('\0', begin);
    const std::string word = arguments.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (std::find(drop.begin(), drop.end(), word) == drop.end()) {
      command += ' ';
      command += shell_quoted(word); // (not " " + …: GCC 12 warns falsely of an overlapping copy there)
    }
    begin = end == std::string::npos ? arguments.size() : end + 1;
  }
  return append.empty() ? command : command + " " + std::string(append);
}

} // namespace hazsim::cli
