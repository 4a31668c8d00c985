#include "hazsim/study/study.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/results/resumable_sweep.hpp"
#include "hazsim/results/sweep_journal.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/study/generated_scenario.hpp"
#include "hazsim/study/scenario_generator.hpp"
#include "hazsim/study/study_report.hpp"

#include <fmt/format.h>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// Whether the member's directory holds an interrupted sweep of exactly this experiment; a journal
// of other inputs (the family file was edited) is discarded by a restart instead.
bool resumable(const fs::path& directory, const Experiment& experiment) {
  if (!SweepJournal::exists(directory)) {
    return false;
  }
  const JournalHeader found = SweepJournal::read_header(directory);
  return !resume_refusal(found, journal_header(experiment, found.block_runs));
}

} // namespace

toml::table stopping_keys(std::optional<double> precision, std::optional<std::uint64_t> max_runs,
                          const std::vector<std::string>& comparisons) {
  toml::table keys;
  if (precision) {
    if (!(*precision > 0 && *precision < 0.5)) {
      throw UsageError(fmt::format("--precision {}: a half-width must lie in (0, 0.5), e.g. 0.02", *precision));
    }
    keys.insert("precision", *precision);
  }
  if (max_runs) {
    if (!precision) {
      throw UsageError("--max-runs caps a precision target's runs: give --precision too");
    }
    keys.insert("max_runs", static_cast<std::int64_t>(*max_runs));
  }
  if (!comparisons.empty()) {
    toml::array entries;
    for (const std::string& entry : comparisons) {
      entries.push_back(entry);
    }
    keys.insert("compare", std::move(entries));
  }
  return keys;
}

std::vector<StudyMember> write_study_scenarios(const FamilySpec& family, const PlannerRegistry& registry,
                                               const ExperimentFiles& files, const fs::path& directory) {
  const Scenario base = load_scenario(family.base, registry);
  const std::string& base_text = base.text; // with `extends` resolved: the generated files extend nothing
  const ResolvedGenerator generator = resolve_generator(family, Dataset::load(paths::dataset_file(files.dataset)));
  const fs::path scenarios = directory / "scenarios";
  fs::remove_all(scenarios); // no file of an earlier, larger count survives
  std::vector<StudyMember> members;
  for (std::uint32_t index = 0; index < family.count; ++index) {
    const GeneratedHazards hazards = generate_hazards(generator, base, index, family.file.string());
    const std::string number = scenario_number(index, family.count);
    for (std::size_t v = 0; v <= family.variants.size(); ++v) {
      const VariantSpec* variant = v == 0 ? nullptr : &family.variants[v - 1];
      StudyMember member{index, number, variant ? variant->name : "base", hazards.summary, {}, {}};
      const std::string name = number + (variant ? "-" + variant->name : "");
      member.scenario_file = scenarios / (name + ".toml");
      member.directory = directory / "sweeps" / name;
      write_file_atomically(member.scenario_file,
                            generated_scenario_text(family, base_text, base, hazards, index, variant));
      members.push_back(std::move(member));
    }
  }
  return members;
}

std::optional<SweepOutcomes> sweep_study_member(const StudyMember& member, const PlannerRegistry& registry,
                                                const StudyOptions& options, bool& reused) {
  const auto loaded = load_experiment(member.scenario_file, options.files, registry, {.records = RecordsMode::all});
  ResumableSweepOptions sweep;
  sweep.directory = member.directory;
  sweep.policy = resumable(member.directory, *loaded->experiment) ? JournalPolicy::resume : JournalPolicy::restart;
  sweep.reuse = true;
  sweep.stop_requested = options.stop_requested;
  sweep.runner = options.runner;
  const ResumableSweepOutcome swept = run_resumable_sweep(*loaded->experiment, registry, sweep);
  reused = swept.reused;
  if (swept.interrupted()) {
    return std::nullopt;
  }
  SweepOutcomes outcomes = read_sweep_outcomes(swept.results);
  outcomes.description = member.summary;
  return outcomes;
}

StudyOutcome run_study(const FamilySpec& family, const PlannerRegistry& registry, const StudyOptions& options) {
  StudyOutcome outcome;
  if (options.restart) {
    fs::remove_all(options.directory / "sweeps");
  }
  FamilySpec keyed = family; // the options' keys after the family's own
  for (auto&& [key, value] : options.scenario_keys) {
    keyed.overrides.insert_or_assign(key.str(), value);
  }
  outcome.members = write_study_scenarios(keyed, registry, options.files, options.directory);
  write_file_atomically(options.directory / "family.toml", family.text); // what the study ran
  for (std::size_t m = 0; m < outcome.members.size(); ++m) {
    const StudyMember& member = outcome.members[m];
    if (options.starting) {
      options.starting(member, m, outcome.members.size());
    }
    bool reused = false;
    std::optional<SweepOutcomes> swept = sweep_study_member(member, registry, options, reused);
    if (!swept) {
      outcome.interrupted = true;
      return outcome;
    }
    (reused ? outcome.reused : outcome.simulated) += 1;
    if (options.finished) {
      options.finished(member, reused);
    }
    outcome.outcomes.push_back(std::move(*swept));
  }
  outcome.vision_source = outcome.outcomes.empty() ? "none" : outcome.outcomes.front().vision_source;
  write_study_report(family, outcome, options.directory);
  return outcome;
}

} // namespace hazsim
