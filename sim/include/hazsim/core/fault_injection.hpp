#pragma once
//! \file fault_injection.hpp
//! Named fault points for the crash-safety and signal tests. A point is a place in the code with
//! a name and an index (usually a block's); the environment chooses what happens there:
//! - `HAZSIM_TEST_KILL_AT=<point>:<index>`: the process sends itself SIGKILL — no clean-up runs,
//!   exactly as if the power failed.
//! - `HAZSIM_TEST_PAUSE_AT=<point>:<index>` (with `HAZSIM_TEST_PAUSED_FILE=<path>`): the thread
//!   that reaches the point writes that file, then waits until a signal asks the process to stop
//!   (`stop_requested`, core/stop_on_signals.hpp) and goes on. A test waits for the file, signals,
//!   and so knows the state the process was in when the signal came, whatever the machine's speed.
//!   (Without a stop it waits at most ten minutes, then aborts: a test that forgot to signal.)
//! The points (docs/data-formats.md, "Sweep journal"): `block-temporary` (a block's file is
//! written under its temporary name, not yet renamed), `block-committed` (renamed and fsynced),
//! `run-simulated` (a run's missions in every cell simulated, the run
//! not yet counted in its block; index: the run), `results-temporary` (results.h5 written, not
//! renamed; index 0) and `results-committed`
//! (results.h5 and the summaries in place, the journal not yet removed; index 0). In an MPI job,
//! `rank<R>-block` (R ≥ 1) is rank R's once it has simulated its block number `index` (counted
//! from 0 over the job), before sending it to rank 0.

#include <cstdint>
#include <string_view>

namespace hazsim {

//! Whether HAZSIM_TEST_KILL_AT or HAZSIM_TEST_PAUSE_AT is set: read once by a loop whose points
//! come too often to read the environment at each (the sweep's `run-simulated`).
bool fault_points_requested();

//! Does what HAZSIM_TEST_KILL_AT or HAZSIM_TEST_PAUSE_AT asks at this point and index, if either
//! names it; otherwise nothing.
void reach_fault_point(std::string_view point, std::uint64_t index);

} // namespace hazsim
