#pragma once
//! \file leaderboard_report.hpp
//! The leaderboard's tables. leaderboard.csv, one row per set × planner label × modality × τ and
//! one with tau = "mean" (the mean over τ):
//!   planner,modality,scenario_set,tau,runs,rate,gain_vs_baseline,gain_ci_low,gain_ci_high,
//!   gap_closed,us_per_decision,gain_vs_reference,reference_ci_low,reference_ci_high,timed_decisions,
//!   gap_ci_low,gap_ci_high
//! rates and gains as fractions; gains paired run by run (per τ: the Wald interval of the paired
//! difference; mean: each run's difference averaged over τ, normal interval); gap_closed =
//! (planner − reference) / (reference's oracle − reference), same modality and runs, empty where the
//! oracle gains nothing (its interval, mean rows only: the delta method on the runs' differences
//! from the reference, planner's and oracle's, averaged over τ); us_per_decision measured (decision_timing.hpp) — the one column that is
//! not reproducible. leaderboard.md: the same, mean over τ, per set, with how it was obtained.

#include "hazsim/io/table.hpp"
#include "hazsim/study/leaderboard.hpp"

#include <filesystem>
#include <vector>

namespace hazsim {

//! The rows as a table (io/table.hpp): leaderboard.csv's columns, and for people the success, the
//! gains with their intervals (against the baseline and against `reference`), the gap closed and
//! the decision time; the set too when `with_set`.
ExportTable leaderboard_table(const std::vector<const LeaderboardRow*>& rows, const std::string& reference,
                              bool with_set = false);

void write_leaderboard_csv(const std::vector<LeaderboardRow>& rows, const std::filesystem::path& file);
void write_leaderboard_markdown(const LeaderboardSpec& spec, const LeaderboardOutcome& outcome,
                                const std::filesystem::path& file);

} // namespace hazsim
