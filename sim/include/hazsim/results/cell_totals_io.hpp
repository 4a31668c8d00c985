#pragma once
//! \file cell_totals_io.hpp
//! The per-cell totals of a sweep as one uint64 or float64 dataset per field, [cells] each, with one
//! set of names — runs, successes, hazard, step_cap, stranded, steps, replans, time, path_length,
//! both, only_cell, only_baseline, neither, `trapped` for a scenario with closures, and
//! compared_both, compared_only_cell, compared_only_other, compared_neither for one with "A=B"
//! comparisons, and in the journal the exact sums' digits — in the
//! journal's block files (`totals/`) and in results.h5 (`cells/`). The one writer and reader of
//! those fields.

#include "hazsim/engine/sweep.hpp"
#include "hazsim/io/h5.hpp"

#include <span>
#include <vector>

namespace hazsim {

class Experiment;

//! Which of the optional fields an experiment's totals are written with: `trapped` only for a
//! scenario with closures and the compared counts only for one with "A=B" comparisons, so that
//! the files of every other scenario stay as they were.
struct CellTotalsFields {
  bool trapped = false;
  bool compared = false;
  //! Also the exact sums' digits (time_digits, path_length_digits: [cells × ExactSum::kDigits]
  //! uint32), beside the rounded sums: in the journal, whose totals later blocks add to; results.h5
  //! keeps the rounded sums only.
  bool exact = false;
  static CellTotalsFields of(const Experiment& experiment);
};

//! Writes every field of `totals` into `group`.
void write_cell_totals(const h5::Node& group, std::span<const CellTotals> totals, CellTotalsFields fields);
//! Reads them back; each dataset must hold exactly `cells` values (an optional field, when
//! absent, is 0). Without digits, an exact sum is the rounded sum (whose value() it gives back).
std::vector<CellTotals> read_cell_totals(const h5::Node& group, std::size_t cells);

} // namespace hazsim
