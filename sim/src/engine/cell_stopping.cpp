#include "hazsim/engine/cell_stopping.hpp"

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/scenario/experiment.hpp"

namespace hazsim {

bool cells_may_stop(const Experiment& experiment) {
  return experiment.scenario().precision.has_value() || !experiment.comparisons().empty();
}

const PairedCounts& comparison_counts(const CellComparison& comparison, std::span<const CellTotals> totals) {
  const CellTotals& total = totals[comparison.cell];
  return comparison.with_baseline ? total.versus_baseline : total.versus_compared;
}

ComparisonDecision comparison_decision(const PairedCounts& counts, std::optional<double> precision) {
  if (counts.total() == 0) {
    return ComparisonDecision::open;
  }
  if (difference_excludes_zero(counts)) {
    return difference_confidence_sequence(counts).low > 0 ? ComparisonDecision::higher : ComparisonDecision::lower;
  }
  return precision && difference_half_width(counts) <= *precision ? ComparisonDecision::within
                                                                    : ComparisonDecision::open;
}

std::vector<std::uint8_t> cells_still_running(const Experiment& experiment, std::span<const CellTotals> totals) {
  const std::optional<double> precision = experiment.scenario().precision;
  if (!cells_may_stop(experiment)) {
    return std::vector<std::uint8_t>(totals.size(), 1);
  }
  // A cell with no target runs on; one with targets runs while any is open.
  std::vector<std::uint8_t> has_target(totals.size(), precision ? 1 : 0), running(totals.size(), 0);
  if (precision) {
    for (std::size_t c = 0; c < totals.size(); ++c) {
      running[c] = totals[c].runs == 0 || sequence_half_width(totals[c].successes, totals[c].runs) > *precision ? 1 : 0;
    }
  }
  for (const CellComparison& comparison : experiment.comparisons()) {
    const bool open = comparison_decision(comparison_counts(comparison, totals), precision) == ComparisonDecision::open;
    for (const std::size_t c : {comparison.cell, comparison.against}) {
      has_target[c] = 1;
      running[c] = running[c] || open ? 1 : 0;
    }
  }
  for (std::size_t c = 0; c < totals.size(); ++c) {
    running[c] = running[c] || !has_target[c] ? 1 : 0;
  }
  return running;
}

} // namespace hazsim
