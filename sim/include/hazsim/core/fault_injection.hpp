#pragma once
//! \file fault_injection.hpp
//! Deterministic crash injection for the crash-safety tests. When the environment variable
//! HAZSIM_TEST_KILL_AT is "<point>:<index>" and the program reaches that named point with that
//! index, the process sends itself SIGKILL — no clean-up runs, exactly as if the power failed.
//! The points (docs/data-formats.md, "Sweep journal"): `block-temporary` (a block's file is
//! written under its temporary name, not yet renamed), `block-committed` (renamed and fsynced),
//! `results-temporary` (results.h5 written, not renamed; index 0) and `results-committed`
//! (results.h5 and the summaries in place, the journal not yet removed; index 0). In an MPI job,
//! `rank<R>-block` (R ≥ 1) kills rank R once it has simulated its block number `index` (counted
//! from 0 over the job), before sending it to rank 0.

#include <cstdint>
#include <string_view>

namespace hazsim {

//! SIGKILLs the process when HAZSIM_TEST_KILL_AT names this point and index; otherwise nothing.
void crash_at_kill_point(std::string_view point, std::uint64_t index);

} // namespace hazsim
