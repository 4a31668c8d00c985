#include "hazsim/study/leaderboard_report.hpp"

#include "hazsim/io/text_file.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace hazsim {
namespace {

std::string tau_text(int tau) { return tau == 0 ? "mean" : std::to_string(tau); }

std::string points(double difference, double low, double high) {
  return fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]", 100 * difference, 100 * low, 100 * high);
}

// The text columns made for people (gain, vs reference, gap, optimal, regret, achievable): not data.
bool is_for_people_only(const std::string& name) {
  return name == "gain" || name == "versus_reference" || name == "gap" || name == "optimal" || name == "regret_text" ||
         name == "achievable";
}

// The planning limit's columns: for machines always (empty where the set solves none), for people
// only when a row has them.
void append_limit_columns(ExportTable& table, const std::vector<const LeaderboardRow*>& rows) {
  const auto limit_of = [&rows](std::size_t r) -> const std::optional<LimitComparison>& { return rows[r]->limit; };
  const auto estimate = [limit_of](std::optional<MeanEstimate> LimitComparison::*field, int part) {
    return [limit_of, field, part](std::size_t r) -> std::optional<double> {
      const auto& limit = limit_of(r);
      if (!limit || !((*limit).*field)) {
        return std::nullopt;
      }
      const MeanEstimate& e = *((*limit).*field);
      return part == 0 ? e.mean : part < 0 ? e.interval.low : e.interval.high;
    };
  };
  const auto count = [limit_of](std::uint32_t LimitComparison::*field) {
    return [limit_of, field](std::size_t r) -> std::optional<std::int64_t> {
      const auto& limit = limit_of(r);
      return limit ? std::optional<std::int64_t>((*limit).*field) : std::nullopt;
    };
  };
  const bool shown = std::any_of(rows.begin(), rows.end(), [](const LeaderboardRow* row) { return row->limit.has_value(); });
  std::vector<ExportColumn> columns{
      optional_real_column("optimal_rate", [limit_of](std::size_t r) -> std::optional<double> {
        const auto& limit = limit_of(r);
        return limit ? limit->optimal_rate : std::nullopt;
      }).for_machines_only(),
      optional_real_column("regret", estimate(&LimitComparison::regret, 0)).for_machines_only(),
      optional_real_column("regret_ci_low", estimate(&LimitComparison::regret, -1)).for_machines_only(),
      optional_real_column("regret_ci_high", estimate(&LimitComparison::regret, 1)).for_machines_only(),
      optional_real_column("achievable_share", estimate(&LimitComparison::achievable_share, 0)).for_machines_only(),
      optional_real_column("achievable_ci_low", estimate(&LimitComparison::achievable_share, -1)).for_machines_only(),
      optional_real_column("achievable_ci_high", estimate(&LimitComparison::achievable_share, 1)).for_machines_only(),
      optional_integer_column("limit_solved", count(&LimitComparison::solved)).for_machines_only(),
      optional_integer_column("limit_members", count(&LimitComparison::members)).for_machines_only(),
  };
  if (shown) {
    columns.push_back(text_column("optimal", [limit_of](std::size_t r) {
      const auto& limit = limit_of(r);
      if (!limit || !limit->optimal_rate) {
        return limit ? fmt::format("– (0/{})", limit->members) : std::string("–");
      }
      return fmt::format("{:.1f} % ({}/{})", 100 * *limit->optimal_rate, limit->solved, limit->members);
    }).titled("optimal (solved)"));
    columns.push_back(text_column("regret_text", [limit_of](std::size_t r) {
      const auto& limit = limit_of(r);
      return limit && limit->regret ? points(limit->regret->mean, limit->regret->interval.low, limit->regret->interval.high)
                                    : std::string("–");
    }).titled("regret"));
    columns.push_back(text_column("achievable", [limit_of](std::size_t r) {
      const auto& limit = limit_of(r);
      if (!limit || !limit->achievable_share) {
        return std::string("–");
      }
      const MeanEstimate& share = *limit->achievable_share;
      return fmt::format("{:.0f} % [{:.0f}, {:.0f}]", 100 * share.mean, 100 * share.interval.low,
                         100 * share.interval.high);
    }).titled("achievable"));
  }
  for (ExportColumn& column : columns) {
    table.columns.push_back(std::move(column));
  }
}

} // namespace

ExportTable leaderboard_table(const std::vector<const LeaderboardRow*>& rows, const std::string& reference,
                              bool with_set) {
  const auto row_of = [&rows](std::size_t r) -> const LeaderboardRow& { return *rows[r]; };
  const auto real = [row_of](std::string name, double LeaderboardRow::*field) {
    return real_column(std::move(name), [row_of, field](std::size_t r) { return row_of(r).*field; }).for_machines_only();
  };
  const auto gap_bound = [row_of](double Interval::*bound) {
    return [row_of, bound](std::size_t r) {
      const auto& gap = row_of(r).gap_interval;
      return gap ? std::optional((*gap).*bound) : std::nullopt;
    };
  };
  ExportTable table{"leaderboard", rows.size(), {}, {"planner", "modality", "scenario_set", "tau"}};
  table.columns = {
      text_column("planner", [row_of](std::size_t r) { return row_of(r).planner; }),
      text_column("modality", [row_of](std::size_t r) { return row_of(r).modality; }),
      text_column("scenario_set", [row_of](std::size_t r) { return row_of(r).scenario_set; }).titled("set"),
      text_column("tau", [row_of](std::size_t r) { return tau_text(row_of(r).tau); }).for_machines_only(),
      integer_column("runs", [row_of](std::size_t r) { return static_cast<std::int64_t>(row_of(r).runs); }).for_machines_only(),
      real_column("rate", [row_of](std::size_t r) { return row_of(r).rate; })
          .titled("success")
          .shown([](const ExportValue& v) { return fmt::format("{:.1f} %", 100 * std::get<double>(v)); }),
      real("gain_vs_baseline", &LeaderboardRow::gain),
      real("gain_ci_low", &LeaderboardRow::gain_low),
      real("gain_ci_high", &LeaderboardRow::gain_high),
      text_column("gain", [row_of](std::size_t r) {
        return points(row_of(r).gain, row_of(r).gain_low, row_of(r).gain_high);
      }).titled("gain"),
      text_column("versus_reference", [row_of](std::size_t r) {
        return points(row_of(r).gain_over_reference, row_of(r).reference_low, row_of(r).reference_high);
      }).titled("vs " + reference),
      optional_real_column("gap_closed", [row_of](std::size_t r) { return row_of(r).gap_closed; }).for_machines_only(),
      text_column("gap", [row_of](std::size_t r) {
        const LeaderboardRow& row = row_of(r);
        if (!row.gap_closed) {
          return std::string("–");
        }
        return row.gap_interval ? fmt::format("{:.0f} % [{:.0f}, {:.0f}]", 100 * *row.gap_closed,
                                              100 * row.gap_interval->low, 100 * row.gap_interval->high)
                                : fmt::format("{:.0f} %", 100 * *row.gap_closed);
      }).titled("gap closed"),
      real_column("us_per_decision", [row_of](std::size_t r) { return row_of(r).us_per_decision; })
          .titled("µs/decision")
          .shown(fixed(1)),
      real("gain_vs_reference", &LeaderboardRow::gain_over_reference),
      real("reference_ci_low", &LeaderboardRow::reference_low),
      real("reference_ci_high", &LeaderboardRow::reference_high),
      integer_column("timed_decisions", [row_of](std::size_t r) { return static_cast<std::int64_t>(row_of(r).timed_decisions); })
          .for_machines_only(),
      optional_real_column("gap_ci_low", gap_bound(&Interval::low)).for_machines_only(),
      optional_real_column("gap_ci_high", gap_bound(&Interval::high)).for_machines_only(),
  };
  append_limit_columns(table, rows);
  // The text columns made for people (gain, vs reference, gap) are not data: CSV and SQLite keep
  // the numbers they are made of.
  for (ExportColumn& column : table.columns) {
    if (column.name == "scenario_set") {
      column.for_people = with_set;
    }
    if (is_for_people_only(column.name)) {
      column.type = ExportType::real; // right-aligned
    }
  }
  return table;
}

namespace {

// The columns of leaderboard.csv: the table without the columns made for people.
ExportTable machine_columns(ExportTable table) {
  std::erase_if(table.columns, [](const ExportColumn& c) { return is_for_people_only(c.name); });
  return table;
}

} // namespace

void write_leaderboard_csv(const std::vector<LeaderboardRow>& rows, const std::filesystem::path& file) {
  std::vector<const LeaderboardRow*> all;
  for (const LeaderboardRow& row : rows) {
    all.push_back(&row);
  }
  write_file_atomically(file, table_csv(machine_columns(leaderboard_table(all, ""))));
}

void write_leaderboard_markdown(const LeaderboardSpec& spec, const LeaderboardOutcome& outcome,
                                const std::filesystem::path& file) {
  std::string text = fmt::format("# Leaderboard: {}\n\n{}\n\n", spec.name, spec.description);
  text += fmt::format(
      "Every planner × modality × τ ∈ {{{}}} on the same runs of each scenario ({} runs per scenario; a family "
      "counts its base variant), so every comparison is paired run by run. **gain** is the success rate minus "
      "the baseline's (`{}`), **vs {}** minus the reference's with the same modality, both in points with 95 % "
      "intervals, means over τ (each run's difference averaged over τ). **gap closed** = (planner − {}) / "
      "({} with oracle − {}), same modality, from the mean rates, with the paired delta-method interval of that "
      "ratio over the runs. **µs/decision** is measured: wall-clock time "
      "of the planner's calls over the first {} runs of each cell of the set's first scenario, on one thread "
      "after the sweeps (it varies with the machine; the other columns are reproducible bit for bit).{}\n\n",
      fmt::join(spec.taus, ", "), outcome.rows.empty() ? 0 : outcome.rows.front().runs, spec.baseline,
      spec.reference, spec.reference, spec.reference, spec.reference, spec.timing_runs,
      outcome.vision_source == "surrogate" ? " Vision comes from the SURROGATE CNN (Table I's calibration), not a "
                                             "trained network."
                                           : "");
  std::vector<std::string> sets;
  for (const LeaderboardRow& row : outcome.rows) {
    if (sets.empty() || sets.back() != row.scenario_set) {
      sets.push_back(row.scenario_set);
    }
  }
  for (const std::string& set : sets) {
    std::uint64_t runs = 0;
    for (const LeaderboardRow& row : outcome.rows) {
      if (row.scenario_set == set) {
        runs = row.runs;
      }
    }
    text += fmt::format("## {} ({} missions per cell)\n\n", set, runs);
    std::vector<const LeaderboardRow*> means;
    for (const LeaderboardRow& row : outcome.rows) {
      if (row.scenario_set == set && row.tau == 0) {
        means.push_back(&row);
      }
    }
    text += table_markdown(leaderboard_table(means, spec.reference));
    text += "\n";
    if (std::any_of(means.begin(), means.end(), [](const LeaderboardRow* row) { return row->limit.has_value(); })) {
      text += fmt::format(
          "**The planning limit.** **optimal** is the exact optimal success with the row's modality (`hazsim solve`: "
          "dynamic programming over the information states of the scenario's own model, no sampling), the mean over "
          "the scenarios it solved at every τ within the set's state limit (in brackets: solved of all); **regret** "
          "is that optimum minus the planner's success on the same scenarios, run by run, in points with its 95 % "
          "interval (the optimum is exact, so the interval is the planner's sampling error); **achievable** = "
          "(optimal − {0}) / ({0} with oracle − {0}) on the same scenarios and runs: the share of the oracle's "
          "headroom that any planner with this information can reach. The states and time of every cell, and "
          "the reason for each refusal: sets/{1}/limit.csv.\n\n",
          spec.reference, set);
    }
  }
  text += "Per τ: leaderboard.csv. Each scenario's sweep: sets/<set>/sweeps/<NNN>/results.h5.\n";
  write_file_atomically(file, text);
}

} // namespace hazsim
