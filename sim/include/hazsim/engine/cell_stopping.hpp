#pragma once
//! \file cell_stopping.hpp
//! Which cells of a sweep go on simulating (docs/semantics.md §6.4, §6.5). A cell runs while one
//! of its targets is open: with a precision target, until its anytime-valid interval is within
//! the target of its rate on each side; in a comparison (the key `compare`), until the paired
//! difference's anytime-valid interval excludes 0 or (with a precision target) is within it. A cell
//! with no target at all runs every run. The decision is taken after each block from the totals
//! alone, so it is the same on any number of threads and after a resume, and a stopped cell's
//! later runs are skipped (never simulated).

#include "hazsim/engine/sweep.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace hazsim {

class Experiment;
struct CellComparison;

//! Whether any cell of the experiment may stop before the last run (a precision target or a comparison).
bool cells_may_stop(const Experiment& experiment);

//! 1 for each cell that simulates the next block's runs, given every cell's totals so far.
std::vector<std::uint8_t> cells_still_running(const Experiment& experiment, std::span<const CellTotals> totals);

//! The paired counts of a comparison, from its left cell's totals.
const PairedCounts& comparison_counts(const CellComparison& comparison, std::span<const CellTotals> totals);

//! What a comparison's anytime-valid interval says so far.
enum class ComparisonDecision {
  open,   //!< 0 is inside and (with a precision target) the half-width is above it
  higher, //!< the interval lies above 0: the cell succeeds more often than the other
  lower,  //!< the interval lies below 0
  within, //!< 0 is inside and the half-width is within the precision target
};
ComparisonDecision comparison_decision(const PairedCounts& counts, std::optional<double> precision);

} // namespace hazsim
