#pragma once
//! \file result_guard.hpp
//! The last check before a number is written to a result file: no NaN or infinity may reach
//! `results.h5`, a sweep journal block or `summary.csv`/`summary.md`. Inputs are validated when
//! they are loaded, so a non-finite value here is a defect (of hazsim, or a gap in that
//! validation): it is reported as NonFiniteResult, which the CLI shows as an internal error
//! (exit status 1) naming the file, the run and the cell, and nothing is written.


#include <stdexcept>
#include <string_view>
#include <vector>

namespace hazsim {

class Experiment;
struct RunBlock;
struct CellSummary;

//! A NaN or an infinity about to be written to a result file.
class NonFiniteResult : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

//! Checks every record's time and path length, every planner metric and the block's cumulative totals.
void require_finite_block(const Experiment& experiment, const RunBlock& block, std::string_view destination);
//! Checks every statistic of every cell (rates, intervals, means, paired comparisons).
void require_finite_cells(const Experiment& experiment, const std::vector<CellSummary>& cells,
                          std::string_view destination);

} // namespace hazsim
