#include "hazsim/results/result_guard.hpp"

#include "hazsim/engine/metric_row.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/results/sweep_summary.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hazsim {
namespace {

void require_finite(double value, std::string_view destination, const std::string& what) {
  if (!std::isfinite(value)) {
    throw NonFiniteResult(fmt::format("{}: {}: non-finite value {} (not written)", destination, what, value));
  }
}

// The records' times and lengths and the planners' metrics.
void require_finite_records(const Experiment& experiment, const RunBlock& block, std::string_view destination) {
  for (std::uint64_t r = 0; r < block.runs; ++r) {
    for (std::size_t c = 0; c < block.cells; ++c) {
      const MissionRecord& record = block.records[r * block.cells + c];
      if (!std::isfinite(record.time) || !std::isfinite(record.path_length)) {
        const std::string where = fmt::format("run {}, cell {}", block.first_run + r, experiment.cell_name(c));
        require_finite(record.time, destination, "time of " + where);
        require_finite(record.path_length, destination, "path length of " + where);
      }
    }
  }
  const MetricRow row = MetricRow::of(experiment);
  if (block.metrics.size() != block.runs * row.width()) {
    throw std::logic_error("require_finite_block: the block's metric rows do not fit the experiment's cells");
  }
  for (std::size_t i = 0; i < block.metrics.size(); ++i) {
    if (!std::isfinite(block.metrics[i])) {
      const std::uint64_t r = i / row.width();
      const auto c = static_cast<std::size_t>(
          std::upper_bound(row.offset.begin(), row.offset.end(), i % row.width()) - row.offset.begin() - 1);
      const auto& specs = experiment.scenario().planners[experiment.cells()[c].planner].metrics;
      require_finite(block.metrics[i], destination,
                     fmt::format("metric '{}' of run {}, cell {}", specs[i % row.width() - row.offset[c]].name,
                                 block.first_run + r, experiment.cell_name(c)));
    }
  }
}

} // namespace

void require_finite_block(const Experiment& experiment, const RunBlock& block, std::string_view destination) {
  if (!block.records_elsewhere) { // else whoever kept the records checked them
    require_finite_records(experiment, block, destination);
  }
  // The cumulative totals include the block's own (a sum that is no number or infinite stays so),
  // so they are checked alone when there are any; a rank's block has only its own.
  const std::span<const CellTotals> totals = block.totals.empty() ? block.block_totals : block.totals;
  for (std::size_t c = 0; c < totals.size(); ++c) {
    require_finite(totals[c].time.value(), destination, "summed time of cell " + experiment.cell_name(c));
    require_finite(totals[c].path_length.value(), destination, "summed path length of cell " + experiment.cell_name(c));
  }
}

void require_finite_cells(const Experiment& experiment, const std::vector<CellSummary>& cells,
                          std::string_view destination) {
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const CellSummary& cell = cells[c];
    const std::string name = experiment.cell_name(c);
    const auto check = [&](double value, std::string_view statistic) {
      require_finite(value, destination, fmt::format("{} of cell {}", statistic, name));
    };
    check(cell.rate, "success rate");
    check(cell.interval.low, "ci_low");
    check(cell.interval.high, "ci_high");
    check(cell.totals.time.value(), "summed time");
    check(cell.totals.path_length.value(), "summed path length");
    check(cell.versus_baseline.difference, "difference");
    check(cell.versus_baseline.difference_interval.low, "difference_ci_low");
    check(cell.versus_baseline.difference_interval.high, "difference_ci_high");
    check(cell.versus_baseline.mcnemar_p, "mcnemar_p");
  }
}

} // namespace hazsim
