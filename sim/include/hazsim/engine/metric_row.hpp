#pragma once
//! \file metric_row.hpp
//! Where the planners' per-run metrics (planners/planner_metrics.hpp) of every cell sit in one
//! run's row of metric values: the cells in order, each with as many values as its planner
//! declares (PlannerSpec::metrics), in declaration order. A block of runs holds one such row per
//! run (RunBlock::metrics); a sweep in which no planner declares metrics has rows of width 0.

#include <cstddef>
#include <vector>

namespace hazsim {

class Experiment;

struct MetricRow {
  //! Cell c's k-th metric is at offset[c] + k; offset has one entry per cell and a last one, the
  //! row's width.
  std::vector<std::size_t> offset{0};

  static MetricRow of(const Experiment& experiment);
  std::size_t width() const { return offset.back(); }
  std::size_t count(std::size_t cell) const { return offset[cell + 1] - offset[cell]; }
};

} // namespace hazsim
