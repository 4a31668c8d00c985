// Running a leaderboard (study/leaderboard.hpp): its sets' scenarios written and swept as study
// members, the decisions timed, and the rows computed from the runs, paired.

#include "hazsim/study/leaderboard.hpp"

#include "hazsim/core/stats.hpp"
#include "hazsim/engine/decision_timing.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/scenario/scenario_source.hpp"
#include "hazsim/study/generated_scenario.hpp"
#include "hazsim/study/leaderboard_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <map>
#include <numeric>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// The keys every scenario of the leaderboard gets, whatever its file says (then the options' own).
toml::table scenario_overrides(const LeaderboardSpec& spec, const LeaderboardSet& set, std::uint64_t runs,
                               const toml::table& keys) {
  toml::table overrides;
  overrides.insert("runs", static_cast<std::int64_t>(runs));
  toml::array taus;
  for (int tau : spec.taus) {
    taus.push_back(tau);
  }
  overrides.insert("taus", std::move(taus));
  overrides.insert("planners", spec.planners_of(set));
  overrides.insert("baseline", spec.baseline);
  for (auto&& [key, value] : keys) {
    overrides.insert_or_assign(key.str(), value);
  }
  return overrides;
}

std::vector<StudyMember> write_set_scenarios(const LeaderboardSpec& spec, const LeaderboardSet& set,
                                             const PlannerRegistry& registry, const LeaderboardOptions& options,
                                             const fs::path& directory) {
  const std::uint64_t runs = options.runs.value_or(spec.runs);
  if (!set.family.empty()) {
    FamilySpec family = load_family(set.family);
    family.variants.clear(); // the leaderboard compares planners on each family's base variant
    family.overrides = scenario_overrides(spec, set, runs, options.scenario_keys); // runs and planners too, after the family's own
    family.count = std::min({family.count, set.count.value_or(family.count), options.count.value_or(family.count)});
    return write_study_scenarios(family, registry, options.files, directory);
  }
  std::optional<std::uint32_t> count = set.count;
  if (options.count) {
    count = std::min(count.value_or(*options.count), *options.count);
  }
  const std::vector<fs::path> sources = set_scenario_files(set, count);
  std::vector<StudyMember> members;
  for (std::uint32_t i = 0; i < sources.size(); ++i) {
    const fs::path& source = sources[i];
    const std::string number = scenario_number(i, static_cast<std::uint32_t>(sources.size()));
    StudyMember member{i, number, "base", source.filename().string(), {}, {}};
    member.scenario_file = directory / "scenarios" / (number + ".toml");
    member.directory = directory / "sweeps" / number;
    const std::string header =
        fmt::format("# Written by `hazsim study {}` from {}: its runs, taus, planners and baseline replaced by the\n"
                    "# leaderboard's. Rewritten by every run of the leaderboard: edit those files, not this one.\n",
                    spec.file.filename().string(), source.string());
    write_file_atomically(member.scenario_file,
                          scenario_text_with_overrides(read_scenario_source(source).text, source,
                                                       scenario_overrides(spec, set, runs, options.scenario_keys), header));
    members.push_back(std::move(member));
  }
  return members;
}

// A cell's pooled runs across a set's scenarios: success[member][run].
struct PooledCell {
  std::vector<const std::vector<std::uint8_t>*> success;
  std::uint64_t runs() const {
    std::uint64_t n = 0;
    for (const auto* runs : success) {
      n += runs->size();
    }
    return n;
  }
  double rate() const {
    std::uint64_t ok = 0;
    for (const auto* runs : success) {
      for (std::uint8_t s : *runs) {
        ok += s;
      }
    }
    const std::uint64_t n = runs();
    return n == 0 ? 0.0 : static_cast<double>(ok) / static_cast<double>(n);
  }
};

std::optional<PooledCell> pooled(const std::vector<SweepOutcomes>& members, std::string_view planner,
                                 std::string_view modality, int tau) {
  PooledCell cell;
  for (const SweepOutcomes& member : members) {
    const auto found = member.find(planner, modality, tau);
    if (!found) {
      return std::nullopt;
    }
    cell.success.push_back(&member.success[*found]);
  }
  return cell;
}

// The runs of scenario m that every one of `cells` simulated: all of them, or with a precision
// target or comparisons (whose cells stop early) the shortest prefix.
std::size_t common_runs(std::initializer_list<const std::vector<PooledCell>*> cells, std::size_t m) {
  std::size_t runs = std::numeric_limits<std::size_t>::max();
  for (const std::vector<PooledCell>* list : cells) {
    for (const PooledCell& cell : *list) {
      runs = std::min(runs, cell.success[m]->size());
    }
  }
  return runs;
}

PairedComparison paired(const PooledCell& a, const PooledCell& b) {
  PairedCounts counts;
  for (std::size_t m = 0; m < a.success.size(); ++m) {
    const std::size_t runs = std::min(a.success[m]->size(), b.success[m]->size());
    for (std::size_t run = 0; run < runs; ++run) {
      counts.add((*a.success[m])[run] != 0, (*b.success[m])[run] != 0);
    }
  }
  return compare_paired(counts);
}

// Run by run (over every scenario's runs), a's success minus b's averaged over τ; one list per τ.
std::vector<double> differences_over_tau(const std::vector<PooledCell>& a, const std::vector<PooledCell>& b) {
  std::vector<double> differences;
  const std::size_t members = a.front().success.size();
  for (std::size_t m = 0; m < members; ++m) {
    for (std::size_t run = 0; run < common_runs({&a, &b}, m); ++run) {
      double sum = 0;
      for (std::size_t t = 0; t < a.size(); ++t) {
        sum += static_cast<double>((*a[t].success[m])[run]) - static_cast<double>((*b[t].success[m])[run]);
      }
      differences.push_back(sum / static_cast<double>(a.size()));
    }
  }
  return differences;
}

std::optional<double> gap(double rate, double reference, double oracle) {
  if (!(oracle - reference > 1e-12)) {
    return std::nullopt;
  }
  return (rate - reference) / (oracle - reference);
}

// One (planner, modality) of a set pooled over its scenarios, at every τ, with the cells it is
// compared with (the reference's and the oracle's only when both exist: `comparable`).
struct CurveCells {
  std::vector<PooledCell> cells, baselines, references, oracles;
  bool comparable = true;
};

CurveCells curve_cells(const LeaderboardSpec& spec, const std::string& set, const std::vector<SweepOutcomes>& members,
                       const std::string& planner, const std::string& modality, const std::string& baseline_modality) {
  CurveCells curve;
  for (int tau : spec.taus) {
    const auto cell = pooled(members, planner, modality, tau);
    const auto baseline = pooled(members, spec.baseline, baseline_modality, tau);
    const auto reference = pooled(members, spec.reference, modality, tau);
    const auto oracle = pooled(members, spec.reference, "oracle", tau);
    if (!cell || !baseline) {
      throw UsageError(fmt::format("leaderboard set '{}': no cell {}/{}/τ={} or baseline {}", set, planner, modality,
                                   tau, spec.baseline));
    }
    curve.cells.push_back(*cell);
    curve.baselines.push_back(*baseline);
    curve.comparable = curve.comparable && reference && oracle;
    if (reference && oracle) {
      curve.references.push_back(*reference);
      curve.oracles.push_back(*oracle);
    }
  }
  return curve;
}

// A row against the planning limit, over the τ numbers `ts` (one for a τ row, all for the mean
// row) and the members solved at each of them: run by run, the optimum minus the planner, and for
// the achievable share the optimum and the reference's oracle each minus the reference.
std::optional<LimitComparison> limit_comparison(const LeaderboardSpec& spec, const CurveCells& curve,
                                                const std::vector<MemberLimit>* limits, const std::string& modality,
                                                const std::vector<std::size_t>& ts) {
  if (limits == nullptr) {
    return std::nullopt;
  }
  LimitComparison comparison;
  comparison.members = static_cast<std::uint32_t>(limits->size());
  std::vector<double> regret, reached, headroom;
  double optimum_sum = 0;
  const double count = static_cast<double>(ts.size());
  for (std::size_t m = 0; m < limits->size(); ++m) {
    std::vector<double> optima;
    for (std::size_t t : ts) {
      if (const auto optimum = (*limits)[m].optimum(modality, spec.taus[t])) {
        optima.push_back(*optimum);
      }
    }
    if (optima.size() != ts.size()) {
      continue; // refused at one of the τ
    }
    ++comparison.solved;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      optimum_sum += optima[i] / count;
    }
    const std::size_t runs = curve.comparable ? common_runs({&curve.cells, &curve.references, &curve.oracles}, m)
                                              : common_runs({&curve.cells}, m);
    for (std::size_t run = 0; run < runs; ++run) {
      double d = 0, r = 0, h = 0;
      for (std::size_t i = 0; i < ts.size(); ++i) {
        const std::size_t t = ts[i];
        const double planner = (*curve.cells[t].success[m])[run];
        d += optima[i] - planner;
        if (curve.comparable) {
          const double reference = (*curve.references[t].success[m])[run];
          r += optima[i] - reference;
          h += static_cast<double>((*curve.oracles[t].success[m])[run]) - reference;
        }
      }
      regret.push_back(d / count);
      reached.push_back(r / count);
      headroom.push_back(h / count);
    }
  }
  if (comparison.solved == 0) {
    return comparison;
  }
  comparison.optimal_rate = optimum_sum / comparison.solved;
  comparison.regret = mean_with_interval(regret);
  if (curve.comparable && mean_with_interval(headroom).mean > 1e-12) {
    comparison.achievable_share = ratio_of_means(reached, headroom);
  }
  return comparison;
}

// The row of τ number t.
LeaderboardRow tau_row(const LeaderboardSpec& spec, const CurveCells& curve, std::size_t t, const DecisionTiming& timed,
                       const std::vector<MemberLimit>* limits, const std::string& modality) {
  LeaderboardRow row;
  row.tau = spec.taus[t];
  row.runs = curve.cells[t].runs();
  row.rate = curve.cells[t].rate();
  const PairedComparison gain = paired(curve.cells[t], curve.baselines[t]);
  row.gain = gain.difference;
  row.gain_low = gain.difference_interval.low;
  row.gain_high = gain.difference_interval.high;
  if (curve.comparable) {
    const PairedComparison over = paired(curve.cells[t], curve.references[t]);
    row.gain_over_reference = over.difference;
    row.reference_low = over.difference_interval.low;
    row.reference_high = over.difference_interval.high;
    row.gap_closed = gap(row.rate, curve.references[t].rate(), curve.oracles[t].rate());
  }
  row.us_per_decision = timed.microseconds_per_decision();
  row.timed_decisions = timed.decisions;
  row.limit = limit_comparison(spec, curve, limits, modality, {t});
  return row;
}

// The row of the mean over τ: each run's differences averaged over τ.
LeaderboardRow mean_row(const LeaderboardSpec& spec, const CurveCells& curve, const std::vector<DecisionTiming>& timed,
                        const std::vector<MemberLimit>* limits, const std::string& modality) {
  const double taus = static_cast<double>(spec.taus.size());
  double rate_sum = 0, reference_sum = 0, oracle_sum = 0;
  DecisionTiming total;
  for (std::size_t t = 0; t < spec.taus.size(); ++t) {
    rate_sum += curve.cells[t].rate();
    if (curve.comparable) {
      reference_sum += curve.references[t].rate();
      oracle_sum += curve.oracles[t].rate();
    }
    total.decisions += timed[t].decisions;
    total.seconds += timed[t].seconds;
  }
  LeaderboardRow mean;
  mean.runs = curve.cells.front().runs();
  mean.rate = rate_sum / taus;
  const MeanEstimate gain = mean_with_interval(differences_over_tau(curve.cells, curve.baselines));
  mean.gain = gain.mean;
  mean.gain_low = gain.interval.low;
  mean.gain_high = gain.interval.high;
  if (curve.comparable) {
    const std::vector<double> over_reference = differences_over_tau(curve.cells, curve.references);
    const MeanEstimate over = mean_with_interval(over_reference);
    mean.gain_over_reference = over.mean;
    mean.reference_low = over.interval.low;
    mean.reference_high = over.interval.high;
    mean.gap_closed = gap(mean.rate, reference_sum / taus, oracle_sum / taus);
    if (mean.gap_closed) {
      // Run by run, the planner's and the oracle's differences from the reference: the gap
      // closed is the ratio of their means, with its paired delta-method interval.
      if (const auto ratio = ratio_of_means(over_reference, differences_over_tau(curve.oracles, curve.references))) {
        mean.gap_interval = ratio->interval;
      }
    }
  }
  mean.us_per_decision = total.microseconds_per_decision();
  mean.timed_decisions = total.decisions;
  std::vector<std::size_t> every_tau(spec.taus.size());
  std::iota(every_tau.begin(), every_tau.end(), std::size_t{0});
  mean.limit = limit_comparison(spec, curve, limits, modality, every_tau);
  return mean;
}

// The rows of one set: every (planner, modality) of its first scenario's cells, per τ and mean.
std::vector<LeaderboardRow> set_rows(const LeaderboardSpec& spec, const std::string& set,
                                     const std::vector<SweepOutcomes>& members,
                                     const std::map<std::pair<std::string, std::string>, std::vector<DecisionTiming>>& timing,
                                     const std::vector<MemberLimit>* limits) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const SweepCellOutcome& cell : members.front().cells) {
    const std::pair<std::string, std::string> key{cell.planner, cell.modality};
    if (std::find(pairs.begin(), pairs.end(), key) == pairs.end()) {
      pairs.push_back(key);
    }
  }
  // The baseline's one modality (the spec checked it is a planner; a scenario refuses one without modalities).
  std::string baseline_modality;
  for (const SweepCellOutcome& cell : members.front().cells) {
    if (cell.planner == spec.baseline) {
      baseline_modality = cell.modality;
      break;
    }
  }
  std::vector<LeaderboardRow> rows;
  for (const auto& [planner, modality] : pairs) {
    const CurveCells curve = curve_cells(spec, set, members, planner, modality, baseline_modality);
    const auto& timed = timing.at({planner, modality});
    for (std::size_t t = 0; t <= spec.taus.size(); ++t) {
      LeaderboardRow row = t < spec.taus.size() ? tau_row(spec, curve, t, timed[t], limits, modality)
                                                : mean_row(spec, curve, timed, limits, modality);
      row.planner = planner;
      row.modality = modality;
      row.scenario_set = set;
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

// us_per_decision of every (planner, modality), per τ, on the set's first scenario.
std::map<std::pair<std::string, std::string>, std::vector<DecisionTiming>>
time_set(const LeaderboardSpec& spec, const StudyMember& first, const PlannerRegistry& registry,
         const LeaderboardOptions& options) {
  const auto loaded = load_experiment(first.scenario_file, options.files, registry, {.records = RecordsMode::none});
  const Experiment& experiment = *loaded->experiment;
  std::map<std::pair<std::string, std::string>, std::vector<DecisionTiming>> timing;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    const Cell& c = experiment.cells()[cell];
    const std::pair<std::string, std::string> key{experiment.scenario().planners[c.planner].label,
                                                  std::string(c.modality.name())};
    auto& list = timing[key];
    list.resize(spec.taus.size());
    const auto t = std::find(spec.taus.begin(), spec.taus.end(), c.tau) - spec.taus.begin();
    list[static_cast<std::size_t>(t)] = time_decisions(experiment, registry, cell, spec.timing_runs);
  }
  return timing;
}

} // namespace

std::vector<fs::path> set_scenario_files(const LeaderboardSet& set, std::optional<std::uint32_t> count) {
  if (!set.scenario.empty()) {
    return {set.scenario};
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(set.directory)) {
    if (entry.is_regular_file() && entry.path().extension() == ".toml") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw InputError(fmt::format("leaderboard set '{}': {} holds no scenario (*.toml)", set.name, set.directory.string()));
  }
  files.resize(std::min<std::size_t>(files.size(), count.value_or(files.size())));
  return files;
}

LeaderboardOutcome run_leaderboard(const LeaderboardSpec& spec, const PlannerRegistry& registry,
                                   const LeaderboardOptions& options) {
  LeaderboardOutcome outcome;
  if (options.restart) {
    fs::remove_all(options.directory / "sets");
  }
  write_file_atomically(options.directory / "leaderboard.toml", spec.text); // what was run
  std::vector<std::pair<std::vector<StudyMember>, std::vector<SweepOutcomes>>> sets;
  std::vector<std::optional<std::vector<MemberLimit>>> limits;
  for (const LeaderboardSet& set : spec.sets) {
    const fs::path directory = options.directory / "sets" / set.name;
    std::vector<StudyMember> members = write_set_scenarios(spec, set, registry, options, directory);
    StudyOptions study;
    study.files = options.files;
    study.stop_requested = options.stop_requested;
    study.runner = options.runner;
    std::vector<SweepOutcomes> outcomes;
    for (std::size_t m = 0; m < members.size(); ++m) {
      if (options.starting) {
        options.starting(set.name, members[m], m, members.size());
      }
      bool reused = false;
      std::optional<SweepOutcomes> swept = sweep_study_member(members[m], registry, study, reused);
      if (!swept) {
        outcome.interrupted = true;
        return outcome;
      }
      (reused ? outcome.reused : outcome.simulated) += 1;
      outcomes.push_back(std::move(*swept));
    }
    if (outcome.vision_source.empty()) {
      outcome.vision_source = outcomes.front().vision_source;
    }
    if (set.solve_max_states) {
      if (options.solving) {
        options.solving(set.name, members.size());
      }
      limits.push_back(solve_set_limit(members, spec.modalities_of(set), spec.taus, *set.solve_max_states,
                                       directory / "limit", options.files, registry));
    } else {
      limits.emplace_back();
    }
    sets.emplace_back(std::move(members), std::move(outcomes));
  }
  // Timed after every sweep, one cell at a time on this thread, so the sweeps' threads do not compete.
  for (std::size_t s = 0; s < spec.sets.size(); ++s) {
    const auto timing = time_set(spec, sets[s].first.front(), registry, options);
    const std::vector<LeaderboardRow> rows =
        set_rows(spec, spec.sets[s].name, sets[s].second, timing, limits[s] ? &*limits[s] : nullptr);
    outcome.rows.insert(outcome.rows.end(), rows.begin(), rows.end());
  }
  outcome.csv = options.directory / "leaderboard.csv";
  outcome.markdown = options.directory / "leaderboard.md";
  write_leaderboard_csv(outcome.rows, outcome.csv);
  write_leaderboard_markdown(spec, outcome, outcome.markdown);
  return outcome;
}

} // namespace hazsim
