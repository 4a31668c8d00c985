#pragma once
//! \file block_totals.hpp
//! Adding a block's records to the per-cell totals (and the mission and replan counts an outcome
//! derives from them). The totals are integer counts and sums taken
//! in run order, so whoever adds the blocks — the sweep's thread handing a block off, or rank 0 of
//! an MPI job receiving blocks from other ranks — gets the same bits as long as it adds them in
//! run order.

#include "hazsim/engine/sweep.hpp"

#include <vector>

namespace hazsim {

//! Adds every run of `block` to `totals` (one per cell), the paired counts against each cell's
//! baseline (Experiment::baseline_cell) and compared cell (Experiment::compared_cell) included.
void add_block_totals(const Experiment& experiment, const RunBlock& block, std::vector<CellTotals>& totals);

//! Sets outcome.missions and outcome.replans from outcome.totals (every cell's runs and replans).
void count_missions_and_replans(SweepOutcome& outcome);

} // namespace hazsim
