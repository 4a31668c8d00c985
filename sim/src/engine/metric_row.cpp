#include "hazsim/engine/metric_row.hpp"

#include "hazsim/scenario/experiment.hpp"

namespace hazsim {

MetricRow MetricRow::of(const Experiment& experiment) {
  MetricRow row;
  for (const Cell& cell : experiment.cells()) {
    row.offset.push_back(row.width() + experiment.scenario().planners[cell.planner].metrics.size());
  }
  return row;
}

} // namespace hazsim
