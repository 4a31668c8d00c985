#pragma once
//! \file owned_run_block.hpp
//! A block of runs (RunBlock) with its own storage: what outlives the sweep's buffers — a block
//! queued for the journal's writer thread, or one simulated by an MPI rank and sent to rank 0.

#include "hazsim/engine/sweep.hpp"

#include <vector>

namespace hazsim {

struct OwnedRunBlock {
  std::uint64_t first_run = 0, runs = 0;
  std::size_t cells = 0;
  std::vector<MissionRecord> records;
  std::vector<VertexIndex> starts;
  std::vector<CellTotals> totals; //!< cumulative; empty for a block not yet added to a sweep's totals
  std::vector<double> metrics;
  std::vector<CellTotals> block_totals; //!< this block's runs alone
  bool records_elsewhere = false;       //!< RunBlock::records_elsewhere

  static OwnedRunBlock copy_of(const RunBlock& block) {
    return OwnedRunBlock{block.first_run,
                         block.runs,
                         block.cells,
                         {block.records.begin(), block.records.end()},
                         {block.starts.begin(), block.starts.end()},
                         {block.totals.begin(), block.totals.end()},
                         {block.metrics.begin(), block.metrics.end()},
                         {block.block_totals.begin(), block.block_totals.end()},
                         block.records_elsewhere};
  }
  RunBlock view() const {
    return RunBlock{first_run, runs, cells, records, starts, totals, metrics, block_totals, records_elsewhere};
  }
};

} // namespace hazsim
