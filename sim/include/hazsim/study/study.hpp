#pragma once
//! \file study.hpp
//! Running a scenario family (`hazsim study FAMILY.toml --out DIR`): every generated scenario of
//! every variant is written to `DIR/scenarios/NNN[-variant].toml` and swept, crash-safely, into
//! `DIR/sweeps/NNN[-variant]/` (results/resumable_sweep.hpp), one after the other, each sweep in
//! parallel over its runs. Running the study again continues it: a finished sweep of the same
//! inputs is reused, an interrupted one resumed from its journal, so a study stopped by a crash or
//! Ctrl-C loses at most one block of runs. Then `DIR/study.csv`, `study_gains.csv`,
//! `study_claims.csv` and `study.md` are written (study_report.hpp).

#include "hazsim/engine/sweep_runner.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/study/family.hpp"
#include "hazsim/study/sweep_outcomes.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! One scenario × variant of a study.
struct StudyMember {
  std::uint32_t scenario = 0;
  std::string number;  //!< "007"
  std::string variant; //!< "base" or a variant's name
  std::string summary; //!< what its generator drew
  std::filesystem::path scenario_file, directory;
};

//! Where and how the sweeps of a study file run: the same for a family study and a leaderboard.
struct StudySweepOptions {
  std::filesystem::path directory;
  ExperimentFiles files;
  bool restart = false; //!< discard every sweep of an earlier run of the study first
  const std::atomic<bool>* stop_requested = nullptr; //!< polled between the sweeps' blocks
  SweepRunner* runner = nullptr; //!< who simulates each sweep's runs (ResumableSweepOptions::runner)
  //! Top-level keys every scenario of the study is written with, after the family's (or the
  //! leaderboard's) own: `hazsim study --precision`, `--max-runs`, `--compare` (stopping_keys).
  toml::table scenario_keys;
};

//! The keys `precision`, `max_runs` and `compare` as the options give them (absent ones left out),
//! checked as a scenario's would be (UsageError naming the option).
toml::table stopping_keys(std::optional<double> precision, std::optional<std::uint64_t> max_runs,
                          const std::vector<std::string>& comparisons);

struct StudyOptions : StudySweepOptions {
  //! Called before each member is swept, with its position and whether its results were reused.
  std::function<void(const StudyMember&, std::size_t position, std::size_t members)> starting;
  std::function<void(const StudyMember&, bool reused)> finished;
};

struct StudyOutcome {
  std::vector<StudyMember> members;
  std::vector<SweepOutcomes> outcomes; //!< per member, when complete
  bool interrupted = false;
  std::size_t reused = 0, simulated = 0; //!< members reused as they were, and swept now
  std::string vision_source;             //!< of the first member ("surrogate", "import", "none")
  std::filesystem::path study_csv, gains_csv, claims_csv, markdown;
};

//! Writes every member's scenario file under `directory`/scenarios (rewritten every run: a file of
//! an earlier, larger count does not survive) and lists the members, base variant first per scenario.
std::vector<StudyMember> write_study_scenarios(const FamilySpec& family, const PlannerRegistry& registry,
                                               const ExperimentFiles& files, const std::filesystem::path& directory);

//! Sweeps one member crash-safely into its directory — reusing a finished sweep of the same
//! inputs, resuming an interrupted one — and reads its outcomes back; nothing when the sweep was
//! interrupted (options.stop_requested). `reused` says whether the results were reused.
std::optional<SweepOutcomes> sweep_study_member(const StudyMember& member, const PlannerRegistry& registry,
                                                const StudyOptions& options, bool& reused);

//! Runs (or continues) the study of `family`; InputError for a family or a generated scenario
//! that does not fit the data.
StudyOutcome run_study(const FamilySpec& family, const PlannerRegistry& registry, const StudyOptions& options);

} // namespace hazsim
