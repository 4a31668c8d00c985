#include "hazsim/session/study_file.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/toml_table_reader.hpp"

#include <algorithm>

namespace hazsim {

namespace {

LeaderboardRun run_leaderboard_file(LeaderboardSpec spec, const PlannerRegistry& registry,
                                    const StudyFileOptions& options, const std::filesystem::path& directory) {
  LeaderboardOptions run;
  static_cast<StudySweepOptions&>(run) = options;
  run.directory = directory;
  run.runs = options.runs;
  run.count = options.count;
  run.starting = options.starting;
  run.solving = options.solving;
  LeaderboardOutcome outcome = run_leaderboard(spec, registry, run);
  return {std::move(spec), std::move(outcome)};
}

FamilyRun run_family_file(FamilySpec family, const PlannerRegistry& registry, const StudyFileOptions& options,
                          const std::filesystem::path& directory) {
  StudyOptions study;
  static_cast<StudySweepOptions&>(study) = options;
  study.directory = directory;
  if (options.starting) {
    study.starting = [starting = options.starting](const StudyMember& member, std::size_t position, std::size_t members) {
      starting("", member, position, members);
    };
  }
  StudyOutcome outcome = run_study(family, registry, study);
  return {std::move(family), std::move(outcome)};
}

std::filesystem::path directory_for(const StudyFileOptions& options, const std::string& name) {
  return options.directory.empty() ? paths::results_directory() / name : options.directory;
}

} // namespace

bool StudyFileOutcome::interrupted() const {
  return std::visit([](const auto& r) { return r.outcome.interrupted; }, run);
}

std::filesystem::path StudyFileOutcome::kept() const {
  return directory / (std::holds_alternative<FamilyRun>(run) ? "sweeps" : "sets");
}

std::vector<std::filesystem::path> study_base_scenarios(const std::filesystem::path& file) {
  const std::optional<LeaderboardSpec> spec = load_leaderboard_if_one(file);
  if (!spec) {
    return {parse_family(read_file(file), file).base};
  }
  std::vector<std::filesystem::path> scenarios;
  for (const LeaderboardSet& set : spec->sets) {
    if (!set.family.empty()) {
      scenarios.push_back(load_family(set.family).base);
    } else {
      const std::vector<std::filesystem::path> files = set_scenario_files(set, set.count);
      scenarios.insert(scenarios.end(), files.begin(), files.end());
    }
  }
  std::sort(scenarios.begin(), scenarios.end());
  scenarios.erase(std::unique(scenarios.begin(), scenarios.end()), scenarios.end());
  return scenarios;
}

StudyFileOutcome run_study_file(const std::filesystem::path& file, const PlannerRegistry& registry,
                                const StudyFileOptions& options) {
  if (std::optional<LeaderboardSpec> spec = load_leaderboard_if_one(file)) {
    const std::filesystem::path directory = directory_for(options, spec->name);
    return {run_leaderboard_file(std::move(*spec), registry, options, directory), directory};
  }
  if (options.runs || options.count) {
    throw UsageError("runs and count apply to leaderboards, not to a family file (which sets its own)");
  }
  FamilySpec family = parse_family(read_file(file), file);
  const std::filesystem::path directory = directory_for(options, family.name);
  return {run_family_file(std::move(family), registry, options, directory), directory};
}

} // namespace hazsim
