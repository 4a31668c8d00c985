#pragma once
//! \file block_totals.hpp
//! Adding a block's records to the per-cell totals (and the mission and replan counts an outcome
//! derives from them). The totals are integer counts and exact sums (ExactSum), so whoever adds
//! them, in whatever order and grouping — the sweep's thread record by record, or rank 0 of an MPI
//! job adding the totals of blocks simulated by other ranks — gets the same bits.

#include "hazsim/engine/sweep.hpp"

#include <span>
#include <vector>

namespace hazsim {

//! Adds every run of `block` to `totals` (one per cell), the paired counts against each cell's
//! baseline (Experiment::baseline_cell) and compared cell (Experiment::compared_cell) included.
void add_block_totals(const Experiment& experiment, const RunBlock& block, std::vector<CellTotals>& totals);

//! Adds the per-cell totals of a block (`block`, one per cell) to `totals`.
void add_totals(std::span<const CellTotals> block, std::vector<CellTotals>& totals);

//! Sets outcome.missions and outcome.replans from outcome.totals (every cell's runs and replans).
void count_missions_and_replans(SweepOutcome& outcome);

} // namespace hazsim
