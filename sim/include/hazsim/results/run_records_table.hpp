#pragma once
//! \file run_records_table.hpp
//! Every run's record of a finished results.h5 as one table of plain columns, one row per (cell,
//! run): what `hazsim export` writes as its `records` table (export_table.hpp declares it;
//! io/table_csv.hpp, io/table_h5.hpp and export_sqlite.hpp write it) and what the Python layer
//! hands over as a pandas DataFrame. Rows are
//! cell-major, row = cell · runs + run, the transpose of results.h5's [run, cell] datasets. The whole
//! table is held in memory: cells × runs rows of about 40 bytes, plus 9 bytes per row and metric.
//!
//! A planner's per-run metrics become one column per distinct metric name over all cells: a value
//! for every row of a cell whose planner declares the metric, NaN and `present` 0 for the rows of
//! any other cell (exported as an empty CSV field and SQL NULL).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hazsim {

//! One planner metric (planners/planner_metrics.hpp) over every row of a RunRecordsTable.
struct RunMetricColumn {
  std::string name;                  //!< the metric's name: runs/metrics/<c>/<name> in results.h5
  std::vector<double> values;        //!< per row; NaN where `present` is 0
  std::vector<std::uint8_t> present; //!< per row: 1 where the row's cell's planner declares the metric
};

//! Every run's record of a finished results.h5 with records "all", one row per (cell, run),
//! cell-major (all runs of cell 0, then cell 1, ...).
struct RunRecordsTable {
  std::vector<std::string> cell_planner, cell_planner_name, cell_modality; //!< per cell (results.h5 cells/*)
  std::vector<std::int32_t> cell_tau;                                      //!< per cell
  std::uint64_t runs = 0;                                                  //!< runs per cell
  std::vector<std::string> vertex_ids;  //!< map/id: the vertices start and final_vertex index
  std::vector<std::uint32_t> start;     //!< per run (runs/start): run r starts at vertex_ids[start[r]] in every cell
  // Per row (cell · runs + run):
  std::vector<std::uint8_t> success;    //!< 1 when the mission reached an exit
  std::vector<std::uint8_t> end;        //!< MissionEnd as its number: 0 exit, 1 hazard, 2 step cap, 3 stranded
  std::vector<std::uint32_t> steps, replans;
  std::vector<std::uint32_t> final_vertex; //!< index into vertex_ids
  std::vector<double> time, path_length;   //!< mission time and length walked, in results.h5's units
  //! The planners' per-run metrics (runs/metrics/<c>/<name>): one column per distinct metric name
  //! over all cells, in order of first appearance (cell order, then each cell's declaration order).
  std::vector<RunMetricColumn> metrics;

  std::size_t cell_count() const { return cell_planner.size(); }
  std::size_t row_count() const { return cell_planner.size() * runs; }
};

//! Reads the table of the results.h5 at `results`. InputError naming the file and the object when
//! it is not a readable `hazsim-results` file of this version, when it has records "none" (no
//! per-run records: its per-cell summary, results_file.hpp's cell_summaries, is all it holds), or
//! when a record is malformed (a shape; an end code above 3 or a success flag that disagrees with
//! it; a vertex index outside map/id; a time, length or metric that is not finite).
RunRecordsTable read_run_records(const std::filesystem::path& results);

} // namespace hazsim
