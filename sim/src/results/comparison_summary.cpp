#include "hazsim/results/comparison_summary.hpp"

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

namespace hazsim {

std::vector<ComparisonSummary> summarise_comparisons(const Experiment& experiment,
                                                     const std::vector<CellSummary>& cells) {
  std::vector<CellTotals> totals;
  for (const CellSummary& cell : cells) {
    totals.push_back(cell.totals);
  }
  const std::optional<double> precision = experiment.scenario().precision;
  std::vector<ComparisonSummary> comparisons;
  for (const CellComparison& comparison : experiment.comparisons()) {
    const CellSummary& cell = cells[comparison.cell];
    const CellSummary& against = cells[comparison.against];
    const PairedCounts& counts = comparison_counts(comparison, totals);
    comparisons.push_back({cell.planner + "/" + cell.modality, against.planner + "/" + against.modality, cell.tau,
                           counts, compare_paired(counts).difference, difference_confidence_sequence(counts),
                           comparison_decision(counts, precision)});
  }
  return comparisons;
}

std::string decision_text(ComparisonDecision decision, std::optional<double> precision) {
  switch (decision) {
  case ComparisonDecision::higher:
    return "higher";
  case ComparisonDecision::lower:
    return "lower";
  case ComparisonDecision::within:
    return fmt::format("within ±{}", *precision);
  case ComparisonDecision::open:
    break;
  }
  return "undecided at the run cap";
}

ExportTable comparisons_table(const std::vector<ComparisonSummary>& comparisons, std::optional<double> precision) {
  const auto row = [&comparisons](std::size_t r) -> const ComparisonSummary& { return comparisons[r]; };
  const auto count = [row](std::uint64_t PairedCounts::*field) {
    return [row, field](std::size_t r) { return static_cast<std::int64_t>(row(r).counts.*field); };
  };
  ExportTable table{"comparisons", comparisons.size(), {}, {"cell", "against", "tau"}};
  table.columns = {
      text_column("cell", [row](std::size_t r) { return row(r).cell; }),
      text_column("against", [row](std::size_t r) { return row(r).against; }),
      integer_column("tau", [row](std::size_t r) { return static_cast<std::int64_t>(row(r).tau); }).titled("τ"),
      integer_column("runs", [row](std::size_t r) { return static_cast<std::int64_t>(row(r).counts.total()); })
          .titled("paired runs"),
      real_column("difference", [row](std::size_t r) { return row(r).difference; })
          .titled("Δ (points)")
          .shown(signed_points(1)),
      real_column("cs_low", [row](std::size_t r) { return row(r).sequence.low; })
          .titled("anytime-valid low")
          .shown(signed_points(2)), // two decimals: a bound just above 0 is not shown as +0.0
      real_column("cs_high", [row](std::size_t r) { return row(r).sequence.high; })
          .titled("anytime-valid high")
          .shown(signed_points(2)),
      text_column("decision", [row, precision](std::size_t r) { return decision_text(row(r).decision, precision); }),
      integer_column("both", count(&PairedCounts::both)).for_machines_only(),
      integer_column("only_cell", count(&PairedCounts::only_cell)).for_machines_only(),
      integer_column("only_against", count(&PairedCounts::only_baseline)).for_machines_only(),
      integer_column("neither", count(&PairedCounts::neither)).for_machines_only(),
  };
  return table;
}

std::string comparisons_csv(const Experiment& experiment, const std::vector<ComparisonSummary>& comparisons) {
  return table_csv(comparisons_table(comparisons, experiment.scenario().precision));
}

std::string comparisons_markdown(const Experiment& experiment, const std::vector<ComparisonSummary>& comparisons) {
  if (comparisons.empty()) {
    return "";
  }
  const std::optional<double> precision = experiment.scenario().precision;
  const std::string within =
      precision ? fmt::format(", or until it lies within ±{} of Δ with 0 inside (\"within ±{}\")", *precision, *precision)
                : std::string();
  return fmt::format("\n## Comparisons\n\nEach comparison ran its two cells, over the same runs, until the "
                     "anytime-valid 95 % interval of their paired difference Δ = rate(cell) − rate(against) "
                     "(§6.1 and §6.5 of docs/semantics.md) excluded 0 (\"higher\" or \"lower\": the cell succeeds "
                     "more or less often){}, or until the run cap ({} runs); the interval stays valid however "
                     "often it was looked at. Paired runs are the runs both cells simulated.\n\n",
                     within, experiment.scenario().runs) +
         table_markdown(comparisons_table(comparisons, precision));
}

} // namespace hazsim
