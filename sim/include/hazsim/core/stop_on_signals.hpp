#pragma once
//! \file stop_on_signals.hpp
//! Stopping a long call (a sweep, a study) cleanly on Ctrl-C or SIGTERM: while a StopOnSignals
//! lives, either signal sets `stop_requested`, which the sweeps poll between blocks, so they end
//! with every finished block saved. Used by the CLI and by the Python module (whose own handler
//! cannot run while the library holds the thread).

#include <atomic>
#include <csignal>

namespace hazsim {

//! Set by SIGINT and SIGTERM while a StopOnSignals lives.
extern std::atomic<bool> stop_requested;
//! Which signal set it (0: none).
extern std::atomic<int> stop_signal;

//! Installs the handler for SIGINT and SIGTERM while it lives, and clears `stop_requested` and
//! `stop_signal` first. SA_RESETHAND: a second Ctrl-C kills at once (the journal is consistent at
//! every moment, so that is safe too).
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

} // namespace hazsim
