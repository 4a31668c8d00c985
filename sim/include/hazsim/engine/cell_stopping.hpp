#pragma once
//! \file cell_stopping.hpp
//! Which cells of a sweep go on simulating (docs/semantics.md §6.4). Without a precision target,
//! every cell runs every run. With one, a cell stops once its anytime-valid interval is within the
//! target of its rate on each side; the decision is taken after each block from the totals alone,
//! so it is the same on any number of threads and after a resume, and a stopped cell's later runs
//! are skipped (never simulated).

#include "hazsim/engine/sweep.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class Experiment;

//! 1 for each cell that simulates the next block's runs, given every cell's totals so far.
std::vector<std::uint8_t> cells_still_running(const Experiment& experiment, std::span<const CellTotals> totals);

} // namespace hazsim
