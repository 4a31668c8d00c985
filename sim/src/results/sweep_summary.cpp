#include "hazsim/results/sweep_summary.hpp"

#include "hazsim/io/csv_field.hpp"

#include <fmt/format.h>

#include <map>

namespace hazsim {

CellSummary summarise_cell(std::string planner, std::string modality, int tau, const CellTotals& totals,
                           std::optional<std::size_t> baseline) {
  CellSummary summary;
  summary.planner = std::move(planner);
  summary.modality = std::move(modality);
  summary.tau = tau;
  summary.totals = totals;
  const std::uint64_t runs = totals.runs;
  summary.rate = runs ? static_cast<double>(totals.successes) / static_cast<double>(runs) : 0.0;
  summary.interval = wilson_interval(totals.successes, runs);
  summary.baseline = baseline;
  if (baseline) {
    summary.versus_baseline = compare_paired(totals.versus_baseline);
  }
  return summary;
}

std::vector<CellSummary> summarise_cells(const Experiment& experiment, const SweepOutcome& outcome) {
  std::vector<CellSummary> cells;
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const Cell& cell = experiment.cells()[c];
    cells.push_back(summarise_cell(experiment.scenario().planners[cell.planner].label, cell.modality.name(), cell.tau,
                                   outcome.totals[c], experiment.baseline_cell(c)));
  }
  return cells;
}

std::string vision_source_note(const Experiment& experiment) {
  const VisionCache* vision = experiment.inputs().vision;
  if (!vision) {
    return "";
  }
  if (vision->is_surrogate()) {
    return "Vision estimates come from the calibrated SURROGATE of the CNN, not from a real network (" +
           vision->source_detail + ").";
  }
  return "Vision estimates are a real CNN's outputs (" + vision->source_detail + ").";
}

std::string summary_csv(std::string_view vision_source, const std::vector<CellSummary>& cells) {
  std::string text = std::string(kSummaryCsvHeader) + "\n";
  for (const CellSummary& cell : cells) {
    text += fmt::format("{},{},{},{},{},{:.6f},{:.6f},{:.6f},{}\n", csv_field(cell.planner), csv_field(cell.modality),
                        cell.tau, cell.totals.runs, cell.totals.successes, cell.rate, cell.interval.low,
                        cell.interval.high, vision_source);
  }
  return text;
}

std::string summary_csv(const Experiment& experiment, const std::vector<CellSummary>& cells) {
  return summary_csv(experiment.vision_source(), cells);
}

namespace {

std::string percent(double fraction) { return fmt::format("{:.1f}", 100.0 * fraction); }

std::string p_value(double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p); }

// Rows (planner/modality) in cell order, each with its cells by τ.
std::vector<std::pair<std::string, std::map<int, const CellSummary*>>> rows_by_tau(const std::vector<CellSummary>& cells) {
  std::vector<std::pair<std::string, std::map<int, const CellSummary*>>> rows;
  for (const CellSummary& cell : cells) {
    const std::string name = cell.planner + " " + cell.modality;
    if (rows.empty() || rows.back().first != name) {
      rows.emplace_back(name, std::map<int, const CellSummary*>{});
    }
    rows.back().second[cell.tau] = &cell;
  }
  return rows;
}

} // namespace

std::string summary_markdown(const Experiment& experiment, const std::vector<CellSummary>& cells) {
  const Scenario& scenario = experiment.scenario();
  std::string text = fmt::format("# Sweep of `{}`\n\n", scenario.name);
  if (!scenario.description.empty()) {
    text += scenario.description + "\n\n";
  }
  text += fmt::format("- scenario: `{}`; map: {}\n", scenario.file.string(), scenario.map_source);
  text += fmt::format("- {} runs per cell, seed {}, world {}, images {}, step cap {}\n", scenario.runs, scenario.seed,
                      world_model_name(scenario.world), image_draw_name(scenario.images), scenario.step_cap);
  text += scenario.graph.lengths_are_arcs()
              ? std::string("- the map has no lengths (no coordinates, no link lengths): lengths count arcs, and "
                            "times are arcs ÷ speed\n")
              : fmt::format("- lengths in metres, times in seconds at {} m/s; sensing range {} arcs, prior {}\n",
                            scenario.speed, scenario.sensing_range, scenario.prior.name());
  text += fmt::format("- dataset: `{}`\n", experiment.inputs().dataset_file);
  if (experiment.inputs().language) {
    text += fmt::format("- language cache: `{}` ({})\n", experiment.inputs().language_file,
                        experiment.inputs().language->model);
  }
  if (experiment.inputs().vision) {
    text += fmt::format("- vision cache: `{}`\n", experiment.inputs().vision_file);
    text += fmt::format("\n**{}**\n", vision_source_note(experiment));
  }
  text += "\nSuccess rates in %, with 95 % Wilson intervals. Δ is the paired difference with the baseline "
          "(same runs, same worlds) in percentage points, p the exact McNemar p-value.\n";
  for (int tau : scenario.taus) {
    text += fmt::format("\n## τ = {}\n\n", tau);
    text += "| planner | modality | success % | 95 % CI | Δ vs baseline | McNemar p | hazard | step cap | mean steps |\n";
    text += "|---|---|---:|---|---:|---:|---:|---:|---:|\n";
    for (const CellSummary& cell : cells) {
      if (cell.tau != tau) {
        continue;
      }
      const double runs = static_cast<double>(std::max<std::uint64_t>(cell.totals.runs, 1));
      text += fmt::format("| {} | {} | {} | [{}, {}] | {} | {} | {} | {} | {:.1f} |\n", cell.planner, cell.modality,
                          percent(cell.rate), percent(cell.interval.low), percent(cell.interval.high),
                          cell.baseline ? fmt::format("{:+.1f}", 100.0 * cell.versus_baseline.difference) : "—",
                          cell.baseline ? p_value(cell.versus_baseline.mcnemar_p) : "—", cell.totals.hazard,
                          cell.totals.step_cap, static_cast<double>(cell.totals.steps) / runs);
    }
  }
  text += "\n## Mean over τ\n\n| planner | modality | mean success % | mean Δ vs baseline |\n|---|---|---:|---:|\n";
  for (const auto& [name, by_tau] : rows_by_tau(cells)) {
    double rate = 0;
    double difference = 0;
    bool compared = true;
    for (const auto& [tau, cell] : by_tau) {
      rate += cell->rate;
      difference += cell->versus_baseline.difference;
      compared = compared && cell->baseline.has_value();
    }
    const auto count = static_cast<double>(by_tau.size());
    const CellSummary& first = *by_tau.begin()->second;
    text += fmt::format("| {} | {} | {} | {} |\n", first.planner, first.modality, percent(rate / count),
                        compared ? fmt::format("{:+.1f}", 100.0 * difference / count) : "—");
  }
  return text;
}

std::string summary_text(const Experiment& experiment, const std::vector<CellSummary>& cells) {
  const auto& taus = experiment.scenario().taus;
  std::string text = fmt::format("{:<32}", "success % [95% CI]");
  for (int tau : taus) {
    text += fmt::format("{:>20}", fmt::format("τ={}", tau));
  }
  text += fmt::format("{:>10}{:>12}\n", "mean", "mean Δ");
  for (const auto& [name, by_tau] : rows_by_tau(cells)) {
    text += fmt::format("{:<32}", name);
    double rate = 0;
    double difference = 0;
    bool compared = true;
    for (int tau : taus) {
      const auto found = by_tau.find(tau);
      if (found == by_tau.end()) {
        text += fmt::format("{:>20}", "—");
        continue;
      }
      const CellSummary& cell = *found->second;
      text += fmt::format("{:>20}", fmt::format("{:5.1f} [{:4.1f},{:5.1f}]", 100 * cell.rate, 100 * cell.interval.low,
                                                 100 * cell.interval.high));
      rate += cell.rate;
      difference += cell.versus_baseline.difference;
      compared = compared && cell.baseline.has_value();
    }
    const auto count = static_cast<double>(by_tau.size());
    text += fmt::format("{:>10.1f}{:>12}\n", 100 * rate / count,
                        compared ? fmt::format("{:+.1f}", 100 * difference / count) : "—");
  }
  if (const std::string note = vision_source_note(experiment); !note.empty()) {
    text += note + "\n";
  }
  return text;
}

} // namespace hazsim
