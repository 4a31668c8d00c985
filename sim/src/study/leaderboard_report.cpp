#include "hazsim/study/leaderboard_report.hpp"

#include "hazsim/io/file_io.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim {
namespace {

std::string tau_text(int tau) { return tau == 0 ? "mean" : std::to_string(tau); }

std::string points(double difference, double low, double high) {
  return fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]", 100 * difference, 100 * low, 100 * high);
}

} // namespace

void write_leaderboard_csv(const std::vector<LeaderboardRow>& rows, const std::filesystem::path& file) {
  std::string text = "planner,modality,scenario_set,tau,runs,rate,gain_vs_baseline,gain_ci_low,gain_ci_high,"
                     "gap_closed,us_per_decision,gain_vs_reference,reference_ci_low,reference_ci_high,"
                     "timed_decisions,gap_ci_low,gap_ci_high\n";
  for (const LeaderboardRow& row : rows) {
    text += fmt::format("{},{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{},{:.3f},{:.6f},{:.6f},{:.6f},{},{},{}\n",
                        row.planner, row.modality, row.scenario_set, tau_text(row.tau), row.runs, row.rate, row.gain,
                        row.gain_low, row.gain_high, row.gap_closed ? fmt::format("{:.6f}", *row.gap_closed) : "",
                        row.us_per_decision, row.gain_over_reference, row.reference_low, row.reference_high,
                        row.timed_decisions, row.gap_interval ? fmt::format("{:.6f}", row.gap_interval->low) : "",
                        row.gap_interval ? fmt::format("{:.6f}", row.gap_interval->high) : "");
  }
  write_file_atomically(file, text);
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
    text += fmt::format("| planner | modality | success | gain | vs {} | gap closed | µs/decision |\n", spec.reference);
    text += "| --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
    for (const LeaderboardRow& row : outcome.rows) {
      if (row.scenario_set != set || row.tau != 0) {
        continue;
      }
      text += fmt::format("| {} | {} | {:.1f} % | {} | {} | {} | {:.1f} |\n", row.planner, row.modality,
                          100 * row.rate, points(row.gain, row.gain_low, row.gain_high),
                          points(row.gain_over_reference, row.reference_low, row.reference_high),
                          !row.gap_closed    ? std::string("–")
                          : row.gap_interval ? fmt::format("{:.0f} % [{:.0f}, {:.0f}]", 100 * *row.gap_closed,
                                                           100 * row.gap_interval->low, 100 * row.gap_interval->high)
                                             : fmt::format("{:.0f} %", 100 * *row.gap_closed),
                          row.us_per_decision);
    }
    text += "\n";
  }
  text += "Per τ: leaderboard.csv. Each scenario's sweep: sets/<set>/sweeps/<NNN>/results.h5.\n";
  write_file_atomically(file, text);
}

} // namespace hazsim
