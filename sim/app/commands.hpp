#pragma once
// The subcommands of `hazsim`. Each add_* function attaches one subcommand (and its own
// subcommands) to the application; the work itself is done by libhazsim.

#include <CLI/CLI.hpp>

namespace hazsim::cli {

//! Thrown by a command that has said why it stops and ends with a status of its own (130 after
//! SIGINT, as shells do); main returns `status` and prints nothing more.
struct CommandExit {
  int status = 1;
};

void add_data_command(CLI::App& app);
//! `hazsim map info|export|generate`: describing, converting and generating maps.
void add_map_command(CLI::App& app);
//! `hazsim sweep`: every (planner, modality, τ) cell of a scenario; results.h5 and summaries.
void add_sweep_command(CLI::App& app);
//! `hazsim run`: one mission of a sweep replayed, with its event trace.
void add_run_command(CLI::App& app);
//! `hazsim hazard`: a scenario's evolving hazard, run by run.
void add_hazard_command(CLI::App& app);
void add_solve_command(CLI::App& app);
//! `hazsim study`: every scenario of a scenario family swept, and the study's tables.
void add_study_command(CLI::App& app);
//! `hazsim fit spatial`: the spatial planners' coupling fitted on generated families.
void add_fit_command(CLI::App& app);
//! `hazsim claims`: the paper's planning claims on sweeps and studies ("Reproducing the paper").
void add_claims_command(CLI::App& app);
//! `hazsim export`: a finished sweep's records and summary as CSV files or an SQLite database.
void add_export_command(CLI::App& app);
//! `hazsim report`: one self-contained HTML page for a sweep, a study or a leaderboard.
void add_report_command(CLI::App& app);
//! `hazsim planners`: the registered planners and their declared parameters.
void add_planners_command(CLI::App& app);
//! `hazsim bench replan`: full against incremental search on replans recorded from missions.
void add_bench_command(CLI::App& app);

//! `hazsim perceive`: the group every perception subcommand attaches to (created on first use,
//! so that each perception part registers itself independently).
CLI::App& perceive_group(CLI::App& app);
//! `hazsim perceive language` (the language cache, `--table`: Table II) and `hazsim perceive word`.
void add_perceive_language_commands(CLI::App& perceive);
//! `hazsim perceive vision`: the vision cache from imported CNN outputs or the surrogate CNN.
void add_perceive_vision_command(CLI::App& perceive);
//! `hazsim perceive fusion`: Bayesian fusion of vision and words; `--table` measures Table III.
void add_perceive_fusion_command(CLI::App& perceive);
//! `hazsim perceive tempering`: the exponents α_k of tempered fusion, fitted by K-fold on train+val.
void add_perceive_tempering_command(CLI::App& perceive);
//! `hazsim perceive reliability`: Brier score and calibration of each modality's ŝ on the test images.
void add_perceive_reliability_command(CLI::App& perceive);

} // namespace hazsim::cli
