#pragma once
//! \file comparison_summary.hpp
//! What a sweep's comparisons (the key `compare`, docs/semantics.md §6.5) decided: per comparison
//! the two cells, the paired runs it was decided on, the observed difference with its
//! anytime-valid 95 % interval, and the decision. Declared once as a table (io/table.hpp): it is
//! comparisons.csv and the "Comparisons" section of summary.md.

#include "hazsim/core/stats.hpp"
#include "hazsim/engine/cell_stopping.hpp"
#include "hazsim/io/table.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <string>
#include <vector>

namespace hazsim {

struct ComparisonSummary {
  std::string cell;    //!< "risk-aware/VL-10"
  std::string against; //!< "shortest-path/no-sensor"
  int tau = 0;
  PairedCounts counts;   //!< over the runs both cells simulated
  double difference = 0; //!< rate(cell) − rate(against) over those runs
  Interval sequence;     //!< anytime-valid 95 % interval of the difference
  ComparisonDecision decision = ComparisonDecision::open;
};

//! The comparisons of the experiment from its cells' totals (`cells` as summarise_cells gives them).
std::vector<ComparisonSummary> summarise_comparisons(const Experiment& experiment,
                                                     const std::vector<CellSummary>& cells);

//! The decision in words: "higher", "lower", "within ±H" or "undecided at the run cap".
std::string decision_text(ComparisonDecision decision, std::optional<double> precision);

//! One row per comparison: cell, against, tau, runs, difference, cs_low, cs_high, decision and
//! the four paired counts.
ExportTable comparisons_table(const std::vector<ComparisonSummary>& comparisons, std::optional<double> precision);

//! comparisons.csv: table_csv of comparisons_table.
std::string comparisons_csv(const Experiment& experiment, const std::vector<ComparisonSummary>& comparisons);

//! summary.md's section (empty without comparisons): how they were decided, then the table.
std::string comparisons_markdown(const Experiment& experiment, const std::vector<ComparisonSummary>& comparisons);

} // namespace hazsim
