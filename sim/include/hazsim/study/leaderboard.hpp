#pragma once
//! \file leaderboard.hpp
//! A leaderboard (`hazsim study scenarios/leaderboard.toml`): every planner of the file × every
//! modality × τ, on several scenario sets — single scenarios, the base variant of families and
//! directories of scenarios —
//! with the same runs (common random numbers: run r is the same world for every planner), so each
//! planner is compared with the baseline and with the reference (risk-aware) and the oracle run by
//! run. Each scenario is swept as a study member (study.hpp): crash-safe, resumed, reused.
//!
//! ```toml
//! name = "leaderboard"
//! runs = 200                           # per scenario, replacing each scenario's
//! taus = [1, 2, 3, 4]
//! modalities = ["no-sensor", "vision", "VL-10", "oracle"]   # of every planner without its own
//! baseline = "shortest-path"           # a planner label: gains are against it (its one modality)
//! reference = "risk-aware"             # gap_closed = (planner − reference) / (reference's oracle − reference)
//! timing_runs = 20                     # missions per cell timed for us_per_decision
//! [[sets]]
//! name = "iros22"
//! scenario = "iros22.toml"             # relative to the leaderboard file
//! [[sets]]
//! name = "school-blobs"
//! family = "families/school-blobs.toml"
//! count = 10                           # optional: its first scenarios only
//! [[sets]]
//! name = "small"
//! directory = "small"                  # every *.toml in it, by name (count as for a family)
//! modalities = ["no-sensor", "vision", "oracle"]   # optional: the set's, instead of the file's
//! solve_max_states = 2000000           # optional: the planning limit (leaderboard_limit.hpp)
//! [[planners]]                         # as a scenario's [[planners]]; modalities optional
//! name = "risk-aware"
//! ```
//! Written to the output directory: sets/<set>/… (the sweeps), leaderboard.csv, leaderboard.md
//! (leaderboard_report.hpp), leaderboard.toml (what was run).

#include "hazsim/core/stats.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/study/leaderboard_limit.hpp"
#include "hazsim/study/study.hpp"

#include <toml++/toml.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! One scenario set: a scenario file, the base variant of a family, or every scenario file of a
//! directory (a family or a directory optionally only its first `count`).
struct LeaderboardSet {
  std::string name;
  std::filesystem::path scenario;  //!< resolved; exactly one of the three is not empty
  std::filesystem::path family;
  std::filesystem::path directory;
  std::optional<std::uint32_t> count;
  std::vector<std::string> modalities; //!< empty: the leaderboard's
  //! The exact optimum of every member × modality × τ within this many information states, and
  //! every planner's regret against it (leaderboard_limit.hpp); none: no limit is solved.
  std::optional<std::uint64_t> solve_max_states;
  int line = 0;
};

struct LeaderboardSpec : StudyFileHeader {
  std::uint64_t runs = 200;
  std::vector<int> taus{1, 2, 3, 4};
  std::vector<std::string> modalities;
  std::string baseline = "shortest-path";
  std::string reference = "risk-aware";
  std::uint64_t timing_runs = 20;
  std::vector<LeaderboardSet> sets;
  toml::array planners; //!< as the file gives them

  //! The set's modalities, or the leaderboard's.
  const std::vector<std::string>& modalities_of(const LeaderboardSet& set) const;
  //! The planners as a set's scenarios get them: with the set's modalities where they name none.
  toml::array planners_of(const LeaderboardSet& set) const;
};

//! Whether a TOML text is a leaderboard rather than a family: it has `[[sets]]`.
bool is_leaderboard(const toml::table& root);


//! Reads and checks a leaderboard (planners are checked against the registry in each scenario).
//! A file may `extends = "other.toml"` another, as a scenario does (scenario_source.hpp): its keys
//! over the other's, `[[sets]]` and `[[planners]]` replacing the other's, `[[add_planners]]`
//! appended; a set's paths stay relative to the file that wrote them. Only load_leaderboard
//! resolves `extends`.
LeaderboardSpec parse_leaderboard(const std::string& text, const std::filesystem::path& file);
LeaderboardSpec parse_leaderboard_table(const toml::table& root, const std::filesystem::path& file,
                                        const std::string& text);
LeaderboardSpec load_leaderboard(const std::filesystem::path& file);
//! The leaderboard `file` is, its `extends` resolved (a file that extends one is one), or nothing
//! when it is not one (a family file).
std::optional<LeaderboardSpec> load_leaderboard_if_one(const std::filesystem::path& file);

//! The scenario files of a set that is a scenario or a directory, in order (a directory's by name,
//! at most `count`); InputError for a directory without one. Empty for a family's set.
std::vector<std::filesystem::path> set_scenario_files(const LeaderboardSet& set, std::optional<std::uint32_t> count);

//! One row of leaderboard.csv: a planner label × modality × τ on one set (tau 0: the mean over τ).
struct LeaderboardRow {
  std::string planner, modality, scenario_set;
  int tau = 0;
  std::uint64_t runs = 0; //!< missions per τ: scenarios × runs
  double rate = 0;
  double gain = 0, gain_low = 0, gain_high = 0;                  //!< vs the baseline, paired 95 %
  double gain_over_reference = 0, reference_low = 0, reference_high = 0; //!< vs the reference, same modality
  std::optional<double> gap_closed; //!< none where the oracle gains nothing over the reference
  //! tau = mean only: gap_closed's paired 95 % interval (the delta method on the runs' differences)
  std::optional<Interval> gap_interval;
  double us_per_decision = 0;       //!< measured (timing_runs missions per cell on the set's first scenario)
  std::uint64_t timed_decisions = 0;
  //! Against the planning limit, on a set that solves it, over the members whose optimum is within
  //! the set's state limit (at this τ; mean row: at every τ).
  std::optional<LimitComparison> limit;
};

struct LeaderboardOptions : StudySweepOptions {
  std::optional<std::uint64_t> runs;  //!< replaces the file's (a short leaderboard)
  std::optional<std::uint32_t> count; //!< at most this many scenarios of each family
  std::function<void(const std::string& set, const StudyMember&, std::size_t position, std::size_t members)> starting;
  std::function<void(const std::string& set, std::size_t members)> solving; //!< before a set's limit is solved
};

struct LeaderboardOutcome {
  std::vector<LeaderboardRow> rows;
  bool interrupted = false;
  std::size_t simulated = 0, reused = 0;
  std::string vision_source;
  std::filesystem::path csv, markdown;
};

//! Runs (or continues) the leaderboard; InputError for a set or planner that does not fit.
LeaderboardOutcome run_leaderboard(const LeaderboardSpec& spec, const PlannerRegistry& registry,
                                   const LeaderboardOptions& options);

} // namespace hazsim
