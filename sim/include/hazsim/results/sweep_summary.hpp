#pragma once
//! \file sweep_summary.hpp
//! Per-cell statistics of a sweep and the tables made from them, each declared once (io/table.hpp):
//! `summary.csv`, the per-τ tables of `summary.md`, and the table the CLI prints. A surrogate
//! vision cache is named in every one of them.

#include "hazsim/scenario/experiment.hpp"
#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/stats.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/io/table.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

struct CellSummary {
  std::string planner;  //!< the planner's label
  std::string modality;
  int tau = 0;
  CellTotals totals;
  double rate = 0;
  Interval interval;                   //!< 95 % Wilson
  Interval sequence;                   //!< the anytime-valid 95 % interval (core/confidence_sequence.hpp)
  std::optional<std::size_t> baseline; //!< the baseline cell with the same τ
  PairedComparison versus_baseline;    //!< meaningful when baseline is set
};

//! One cell's statistics from its totals: its rate, the rate's Wilson interval and, with a baseline
//! cell, the paired comparison with it. What both a sweep (summarise_cells) and a finished
//! results.h5 (results_file.hpp, cell_summaries) derive a cell's summary with.
CellSummary summarise_cell(std::string planner, std::string modality, int tau, const CellTotals& totals,
                           std::optional<std::size_t> baseline);
std::vector<CellSummary> summarise_cells(const Experiment& experiment, const SweepOutcome& outcome);

//! The table `summary`, one row per cell (planner, modality, tau, runs, successes, rate, ci_low,
//! ci_high, cs_low, cs_high, vision_source): declared once, it is summary.csv (table_csv: every number exact, as
//! `hazsim export` writes it too) and the `summary` table of an export. The last column names the
//! vision source on every row ("surrogate", "import" or "none"), so that no copy of a cell hides
//! that its estimates came from the surrogate.
ExportTable summary_table(const std::vector<CellSummary>& cells, const std::string& vision_source);

//! summary.csv: table_csv of summary_table.
std::string summary_csv(const std::string& vision_source, const std::vector<CellSummary>& cells);
std::string summary_csv(const Experiment& experiment, const std::vector<CellSummary>& cells);
//! summary.md: the scenario, the inputs and one table per τ with the paired comparisons.
std::string summary_markdown(const Experiment& experiment, const std::vector<CellSummary>& cells);
//! A compact table for the terminal: one row per planner/modality, one column per τ.
std::string summary_text(const Experiment& experiment, const std::vector<CellSummary>& cells);

//! What a precision target cost: the missions the cells took, against the fixed design that gives
//! the same worst-case half-width (fixed_runs_for: Wilson at rate ½) in every cell.
struct PrecisionSavings {
  std::uint64_t missions = 0;
  std::uint64_t fixed_runs_per_cell = 0; //!< 0 without a precision target
  std::uint64_t fixed_missions = 0;
};
PrecisionSavings precision_savings(const Scenario& scenario, const std::vector<CellSummary>& cells);

//! One sentence naming where the vision estimates came from ("" when no cell uses vision).
std::string vision_source_note(const Experiment& experiment);

} // namespace hazsim
