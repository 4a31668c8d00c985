#pragma once
//! \file stop_on_signals.hpp
//! Stopping a long call (a sweep, a study) cleanly on Ctrl-C, SIGTERM or SIGUSR1: while a
//! StopOnSignals lives, each sets `stop_requested`, which the sweeps poll between blocks, so they
//! end with every finished block saved. SIGUSR1 is for MPI jobs: mpirun passes it on to every rank
//! and lets the job end by itself, where SIGINT and SIGTERM make mpirun end the job a second later
//! and stop showing the ranks' output. Used by the CLI and by the Python module (whose own handler
//! cannot run while the library holds the thread).

#include <atomic>
#include <csignal>

namespace hazsim {

//! Set by SIGINT, SIGTERM and SIGUSR1 while a StopOnSignals lives.
extern std::atomic<bool> stop_requested;
//! Which signal set it (0: none).
extern std::atomic<int> stop_signal;
//! "SIGINT", "SIGTERM" or "SIGUSR1": the one that set stop_requested ("SIGINT" when none did).
const char* stop_signal_name();

//! Installs the handler for SIGINT, SIGTERM and SIGUSR1 while it lives, and clears `stop_requested` and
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
  struct sigaction previous_user_ {};
};

} // namespace hazsim
