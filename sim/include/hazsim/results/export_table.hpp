#pragma once
//! \file export_table.hpp
//! The two tables of a finished sweep, declared once (io/table.hpp) and rendered by every writer:
//! `hazsim export` writes them as CSV, SQLite or HDF5, and `summary` is also summary.csv:
//!   - `records`: one row per (cell, run), from a RunRecordsTable, cell-major: cell, planner,
//!     planner_name, modality, tau, run, start, success, end, steps, replans, time, path_length,
//!     final_vertex, then `metric_<name>` per planner metric (NULL for a cell without it);
//!   - `summary`: one row per cell, summary.csv itself (sweep_summary.hpp, summary_table).
//! A table refers to the data it was made from, which must outlive it.

#include "hazsim/io/table.hpp"
#include "hazsim/results/run_records_table.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <string>
#include <vector>

namespace hazsim {

//! `records` from every run's record; vertices by their ids, ends by their names (mission_end_name).
ExportTable records_export_table(const RunRecordsTable& table);

} // namespace hazsim
