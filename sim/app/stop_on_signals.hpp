#pragma once
// Stopping a long command (a sweep, a study) cleanly on Ctrl-C or SIGTERM, and telling the user
// the command that continues it.

#include <atomic>
#include <csignal>
#include <initializer_list>
#include <string>
#include <string_view>

namespace hazsim::cli {

//! Set by SIGINT and SIGTERM while a StopOnSignals lives; the library polls it between blocks.
extern std::atomic<bool> stop_requested;
//! Which signal set it (0: none).
extern std::atomic<int> stop_signal;

//! Installs the handler for SIGINT and SIGTERM while it lives. SA_RESETHAND: a second Ctrl-C kills
//! at once (the journal is consistent at every moment, so that is safe too).
class StopOnSignals {
public:
  StopOnSignals();
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

private:
  struct sigaction previous_interrupt_ {};
  struct sigaction previous_terminate_ {};
};

//! This very command line, run from the same directory, without the words `drop` and with
//! `append` added at the end ("" for none); in words when /proc is not there.
std::string this_command_line(std::initializer_list<std::string_view> drop, std::string_view append);

} // namespace hazsim::cli
