#include "hazsim/results/sweep_summary.hpp"

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/engine/cell_stopping.hpp"
#include "hazsim/results/comparison_summary.hpp"
#include "hazsim/scenario/baseline.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"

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
  summary.sequence = rate_confidence_sequence(totals.successes, runs);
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

ExportTable summary_table(const std::vector<CellSummary>& cells, const std::string& vision_source) {
  ExportTable table{"summary", cells.size(), {}, {"planner", "modality", "tau"}};
  table.columns = {
      text_column("planner", [&cells](std::size_t row) { return cells[row].planner; }),
      text_column("modality", [&cells](std::size_t row) { return cells[row].modality; }),
      integer_column("tau", [&cells](std::size_t row) { return cells[row].tau; }),
      integer_column("runs", [&cells](std::size_t row) { return static_cast<std::int64_t>(cells[row].totals.runs); }),
      integer_column("successes",
                     [&cells](std::size_t row) { return static_cast<std::int64_t>(cells[row].totals.successes); }),
      real_column("rate", [&cells](std::size_t row) { return cells[row].rate; }).shown(percent(1)).titled("success %"),
      real_column("ci_low", [&cells](std::size_t row) { return cells[row].interval.low; }).shown(percent(1)),
      real_column("ci_high", [&cells](std::size_t row) { return cells[row].interval.high; }).shown(percent(1)),
      real_column("cs_low", [&cells](std::size_t row) { return cells[row].sequence.low; }).shown(percent(1)),
      real_column("cs_high", [&cells](std::size_t row) { return cells[row].sequence.high; }).shown(percent(1)),
      text_column("vision_source", [vision_source](std::size_t) { return vision_source; }),
  };
  return table;
}

std::string summary_csv(const std::string& vision_source, const std::vector<CellSummary>& cells) {
  return table_csv(summary_table(cells, vision_source));
}

std::string summary_csv(const Experiment& experiment, const std::vector<CellSummary>& cells) {
  return summary_csv(std::string(experiment.vision_source()), cells);
}

namespace {

std::string p_value(double p) { return p < 1e-4 ? fmt::format("{:.1e}", p) : fmt::format("{:.4f}", p); }

// Rows (planner/modality) in cell order, each with its cells by τ.
struct SummaryRow {
  std::string planner, modality;
  std::map<int, const CellSummary*> by_tau;
  double mean_rate() const {
    double sum = 0;
    for (const auto& [tau, cell] : by_tau) {
      sum += cell->rate;
    }
    return sum / static_cast<double>(by_tau.size());
  }
  //! The mean paired difference with the baseline over τ; nothing when a τ has no baseline.
  std::optional<double> mean_difference() const {
    double sum = 0;
    for (const auto& [tau, cell] : by_tau) {
      if (!cell->baseline) {
        return std::nullopt;
      }
      sum += cell->versus_baseline.difference;
    }
    return sum / static_cast<double>(by_tau.size());
  }
};

std::vector<SummaryRow> rows_by_tau(const std::vector<CellSummary>& cells) {
  std::vector<SummaryRow> rows;
  for (const CellSummary& cell : cells) {
    if (rows.empty() || rows.back().planner != cell.planner || rows.back().modality != cell.modality) {
      rows.push_back({cell.planner, cell.modality, {}});
    }
    rows.back().by_tau[cell.tau] = &cell;
  }
  return rows;
}

// summary.md's table for one τ: every cell of that τ with its paired comparison.
ExportTable tau_table(const std::vector<const CellSummary*>& cells, bool with_trapped) {
  const auto cell = [&cells](std::size_t row) -> const CellSummary& { return *cells[row]; };
  const auto compared = [cell](std::size_t row) { return cell(row).baseline.has_value(); };
  ExportTable table{"summary_tau", cells.size(), {}, {"planner", "modality"}};
  table.columns = {
      text_column("planner", [cell](std::size_t row) { return cell(row).planner; }),
      text_column("modality", [cell](std::size_t row) { return cell(row).modality; }),
      real_column("rate", [cell](std::size_t row) { return cell(row).rate; }).titled("success %").shown(percent(1)),
      text_column("ci", [cell](std::size_t row) {
        return fmt::format("[{:.1f}, {:.1f}]", 100 * cell(row).interval.low, 100 * cell(row).interval.high);
      }).titled("95 % CI"),
      optional_real_column("difference",
                           [cell, compared](std::size_t row) {
                             return compared(row) ? std::optional(cell(row).versus_baseline.difference) : std::nullopt;
                           })
          .titled("Δ vs baseline")
          .shown(signed_points(1)),
      optional_real_column("mcnemar_p",
                           [cell, compared](std::size_t row) {
                             return compared(row) ? std::optional(cell(row).versus_baseline.mcnemar_p) : std::nullopt;
                           })
          .titled("McNemar p")
          .shown([](const ExportValue& p) { return p_value(std::get<double>(p)); }),
      integer_column("hazard", [cell](std::size_t row) { return static_cast<std::int64_t>(cell(row).totals.hazard); }),
      integer_column("step_cap", [cell](std::size_t row) { return static_cast<std::int64_t>(cell(row).totals.step_cap); })
          .titled("step cap"),
      real_column("mean_steps",
                  [cell](std::size_t row) {
                    return static_cast<double>(cell(row).totals.steps) /
                           static_cast<double>(std::max<std::uint64_t>(cell(row).totals.runs, 1));
                  })
          .titled("mean steps")
          .shown(fixed(1)),
  };
  if (with_trapped) { // a scenario with closures: the missions every way out of had closed
    table.columns.insert(table.columns.end() - 1, integer_column("trapped", [cell](std::size_t row) {
                           return static_cast<std::int64_t>(cell(row).totals.trapped);
                         }));
  }
  return table;
}

// summary.md's means over τ.
ExportTable means_table(const std::vector<SummaryRow>& rows) {
  ExportTable table{"summary_means", rows.size(), {}, {"planner", "modality"}};
  table.columns = {
      text_column("planner", [&rows](std::size_t row) { return rows[row].planner; }),
      text_column("modality", [&rows](std::size_t row) { return rows[row].modality; }),
      real_column("mean_rate", [&rows](std::size_t row) { return rows[row].mean_rate(); })
          .titled("mean success %")
          .shown(percent(1)),
      optional_real_column("mean_difference", [&rows](std::size_t row) { return rows[row].mean_difference(); })
          .titled("mean Δ vs baseline")
          .shown(signed_points(1)),
  };
  return table;
}

// The terminal's pivot: one row per planner/modality, the rate and its interval per τ, the means.
ExportTable pivot_table(const std::vector<SummaryRow>& rows, const std::vector<int>& taus) {
  ExportTable table{"summary_by_tau", rows.size(), {}, {"planner", "modality"}};
  table.columns.push_back(text_column("row", [&rows](std::size_t row) {
                            return rows[row].planner + " " + rows[row].modality;
                          }).titled("success % [95% CI]"));
  for (const int tau : taus) {
    table.columns.push_back(text_column(fmt::format("tau_{}", tau), [&rows, tau](std::size_t row) {
                              const auto found = rows[row].by_tau.find(tau);
                              if (found == rows[row].by_tau.end()) {
                                return std::string("—");
                              }
                              const CellSummary& cell = *found->second;
                              return fmt::format("{:5.1f} [{:4.1f},{:5.1f}]", 100 * cell.rate, 100 * cell.interval.low,
                                                 100 * cell.interval.high);
                            }).titled(fmt::format("τ={}", tau)));
    table.columns.back().type = ExportType::real; // right-aligned: a number with its interval
  }
  table.columns.push_back(
      real_column("mean", [&rows](std::size_t row) { return rows[row].mean_rate(); }).shown(percent(1)));
  table.columns.push_back(optional_real_column("mean_difference", [&rows](std::size_t row) {
                            return rows[row].mean_difference();
                          })
                              .titled("mean Δ")
                              .shown(signed_points(1)));
  return table;
}

} // namespace

PrecisionSavings precision_savings(const Scenario& scenario, const std::vector<CellSummary>& cells) {
  PrecisionSavings savings;
  for (const CellSummary& cell : cells) {
    savings.missions += cell.totals.runs;
  }
  if (scenario.precision) {
    savings.fixed_runs_per_cell = fixed_runs_for(*scenario.precision);
  } else if (!scenario.comparisons.empty()) { // only the comparisons stop cells: the fixed design is the cap
    savings.fixed_runs_per_cell = scenario.runs;
  }
  savings.fixed_missions = savings.fixed_runs_per_cell * cells.size();
  return savings;
}

namespace {

// What a precision target or comparisons did: the runs each cell took, against the fixed design.
std::string stopping_lines(const Scenario& scenario, const std::vector<CellSummary>& cells) {
  std::uint64_t fewest = scenario.runs, most = 0;
  for (const CellSummary& cell : cells) {
    fewest = std::min(fewest, cell.totals.runs);
    most = std::max(most, cell.totals.runs);
  }
  const PrecisionSavings savings = precision_savings(scenario, cells);
  const double ratio = static_cast<double>(savings.missions) / static_cast<double>(savings.fixed_missions);
  if (!scenario.precision) {
    return fmt::format("- **sequential comparisons**: the cells of a comparison ran until it was decided (see "
                       "Comparisons), every other cell all {} runs; the cells took {} to {} runs, {} missions in all, "
                       "against {} had every cell run them all — {:.2f}× its missions\n",
                       scenario.runs, fewest, most, savings.missions, savings.fixed_missions, ratio);
  }
  const std::string compared = scenario.comparisons.empty()
                                   ? std::string()
                                   : " and, for a cell in a comparison, until each of its comparisons was decided";
  return fmt::format("- **precision target ±{}**: each cell ran until its anytime-valid 95 % interval (§6.1 of "
                     "docs/semantics.md) was within {} of its rate on each side{}, at most {} runs; the cells took "
                     "{} to {} runs, {} missions in all, against {} for the fixed design of the same worst-case "
                     "half-width ({} runs per cell, Wilson interval, looked at once) — {:.2f}× its missions\n",
                     *scenario.precision, *scenario.precision, compared, scenario.runs, fewest, most, savings.missions,
                     savings.fixed_missions, savings.fixed_runs_per_cell, ratio);
}

// Which cell Δ is taken against, and how.
std::string baseline_sentence(const Experiment& experiment) {
  const std::string& baseline = experiment.scenario().baseline;
  if (baseline.empty()) {
    return "The scenario names no baseline (`baseline = \"\"`), so no cell has a paired difference.";
  }
  const auto reference = resolve_cell_reference(experiment.scenario().planners, baseline).reference;
  return fmt::format("Δ is the paired difference with the baseline, {} at the same τ (same runs, same worlds), in "
                     "percentage points, p the exact McNemar p-value.",
                     reference->name());
}

} // namespace

std::string summary_markdown(const Experiment& experiment, const std::vector<CellSummary>& cells) {
  const Scenario& scenario = experiment.scenario();
  std::string text = fmt::format("# Sweep of `{}`\n\n", scenario.name);
  if (!scenario.description.empty()) {
    text += scenario.description + "\n\n";
  }
  text += fmt::format("- scenario: `{}`; map: {}\n", paths::portable(scenario.file), scenario.map_source);
  text += cells_may_stop(experiment) ? stopping_lines(scenario, cells) + "- "
                                      : fmt::format("- {} runs per cell, ", scenario.runs);
  text += fmt::format("seed {}, world {}, images {}, step cap {}\n", scenario.seed,
                      world_model_name(scenario.world), image_draw_name(scenario.images), scenario.step_cap);
  text += scenario.graph.lengths_are_arcs()
              ? std::string("- the map has no lengths (no coordinates, no link lengths): lengths count arcs, and "
                            "times are arcs ÷ speed\n")
              : fmt::format("- lengths in metres, times in seconds at {} m/s; sensing range {} arcs, prior {}\n",
                            scenario.speed, scenario.sensing_range, scenario.prior.name());
  if (!scenario.hazard.is_frozen()) {
    text += fmt::format("- **the hazard evolves during each mission**: {} (docs/semantics.md §3.7)\n",
                        hazard_description(scenario.hazard));
  }
  text += fmt::format("- dataset: `{}`\n", paths::portable(experiment.inputs().dataset_file));
  if (experiment.inputs().language) {
    text += fmt::format("- language cache: `{}` ({})\n", paths::portable(experiment.inputs().language_file),
                        experiment.inputs().language->model);
  }
  if (experiment.inputs().vision) {
    text += fmt::format("- vision cache: `{}`\n", paths::portable(experiment.inputs().vision_file));
    text += fmt::format("\n**{}**\n", vision_source_note(experiment));
  }
  text += "\nSuccess rates in %, with 95 % Wilson intervals. " + baseline_sentence(experiment) + "\n";
  for (int tau : scenario.taus) {
    std::vector<const CellSummary*> of_tau;
    for (const CellSummary& cell : cells) {
      if (cell.tau == tau) {
        of_tau.push_back(&cell);
      }
    }
    text += fmt::format("\n## τ = {}\n\n", tau) + table_markdown(tau_table(of_tau, scenario.hazard.has_closures()));
  }
  text += "\n## Mean over τ\n\n" + table_markdown(means_table(rows_by_tau(cells)));
  return text + comparisons_markdown(experiment, summarise_comparisons(experiment, cells));
}

std::string summary_text(const Experiment& experiment, const std::vector<CellSummary>& cells) {
  std::string text = table_text(pivot_table(rows_by_tau(cells), experiment.scenario().taus));
  if (!experiment.scenario().hazard.is_frozen()) {
    text += "The hazard evolves during each mission: " + hazard_description(experiment.scenario().hazard) + ".\n";
  }
  if (const std::string note = vision_source_note(experiment); !note.empty()) {
    text += note + "\n";
  }
  return text;
}

} // namespace hazsim
