#pragma once
//! \file cell_totals_io.hpp
//! The per-cell totals of a sweep as one uint64 or float64 dataset per field, [cells] each, with one
//! set of names — runs, successes, hazard, step_cap, stranded, steps, replans, time, path_length,
//! both, only_cell, only_baseline, neither, and `trapped` for a scenario with closures — in the
//! journal's block files (`totals/`) and in results.h5 (`cells/`). The one writer and reader of
//! those fields.

#include "hazsim/engine/sweep.hpp"
#include "hazsim/io/h5.hpp"

#include <span>
#include <vector>

namespace hazsim {

//! Writes every field of `totals` into `group`; `trapped` only `with_trapped` (a scenario with
//! closures), so that the files of every other scenario stay as they were.
void write_cell_totals(const h5::Node& group, std::span<const CellTotals> totals, bool with_trapped);
//! Reads them back; each dataset must hold exactly `cells` values (`trapped`, when absent, is 0).
std::vector<CellTotals> read_cell_totals(const h5::Node& group, std::size_t cells);

} // namespace hazsim
