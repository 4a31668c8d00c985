#pragma once
//! \file study_file.hpp
//! `hazsim study FILE` and `hazsim.study(FILE)`: a study file is a family of scenarios or a
//! leaderboard (it has `[[sets]]`); one function tells them apart and runs either, so that both
//! front ends take the same options and refuse the same mistakes in the same words.

#include "hazsim/study/leaderboard.hpp"
#include "hazsim/study/study.hpp"

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hazsim {

//! `directory` empty: <results>/<the file's name>.
struct StudyFileOptions : StudySweepOptions {
  std::optional<std::uint64_t> runs;  //!< a leaderboard's runs per scenario (refused for a family)
  std::optional<std::uint32_t> count; //!< at most this many scenarios per family of a leaderboard (likewise)
  //! Before each sweep: the set ("" in a family study), the member, its position and the count.
  std::function<void(const std::string& set, const StudyMember&, std::size_t position, std::size_t members)> starting;
  std::function<void(const std::string& set, std::size_t members)> solving; //!< a leaderboard set's limit, before
};

struct FamilyRun {
  FamilySpec family;
  StudyOutcome outcome;
};
struct LeaderboardRun {
  LeaderboardSpec spec;
  LeaderboardOutcome outcome;
};

//! What ran, with the directory it wrote.
struct StudyFileOutcome {
  std::variant<FamilyRun, LeaderboardRun> run;
  std::filesystem::path directory;
  bool interrupted() const;
  //! Where an interrupted run kept its finished sweeps (`sweeps/` of a family, `sets/` of a leaderboard).
  std::filesystem::path kept() const;
};

//! The scenarios a study file's members are made from: a family's base; every set's scenario, its
//! family's base or the scenarios of its directory, for a leaderboard. A front end runs the Python
//! files they name (their key `python`) before the study, so that their planners are known.
std::vector<std::filesystem::path> study_base_scenarios(const std::filesystem::path& file);

//! Reads `file` and runs the family's study or the leaderboard. UsageError for `runs` or `count`
//! with a family; InputError for a file that is neither.
StudyFileOutcome run_study_file(const std::filesystem::path& file, const PlannerRegistry& registry,
                                const StudyFileOptions& options);

} // namespace hazsim
