#pragma once
//! \file export_table.hpp
//! The tables `hazsim export` writes, as typed columns that the CSV writer (export_csv.hpp) and the
//! SQLite writer (export_sqlite.hpp) both read, so that both formats hold the same columns:
//!   - `records`: one row per (cell, run), from a RunRecordsTable, cell-major: cell, planner,
//!     planner_name, modality, tau, run, start, success, end, steps, replans, time, path_length,
//!     final_vertex, then `metric_<name>` per planner metric (NULL for a cell without it);
//!   - `summary`: one row per cell, summary.csv's columns (planner, modality, tau, runs, successes,
//!     rate, ci_low, ci_high, vision_source) from the cells' CellSummary.
//! A table refers to the data it was made from, which must outlive it.

#include "hazsim/results/run_records_table.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hazsim {

enum class ExportType { integer, real, text };

//! A field: NULL, an integer, a real or text.
using ExportValue = std::variant<std::monostate, std::int64_t, double, std::string_view>;

struct ExportColumn {
  std::string name;
  ExportType type = ExportType::integer;
  bool nullable = false;                           //!< only a metric column has NULLs
  std::function<ExportValue(std::size_t row)> value;
};

struct ExportTable {
  std::string name;
  std::size_t rows = 0;
  std::vector<ExportColumn> columns;
  std::vector<std::string> key; //!< the columns that identify a row (SQLite's PRIMARY KEY)
};

//! `records` from every run's record; vertices by their ids, ends by their names (mission_end_name).
ExportTable records_export_table(const RunRecordsTable& table);
//! `summary` from the cells' summaries and the sweep's vision source.
ExportTable summary_export_table(const std::vector<CellSummary>& cells, const std::string& vision_source);

} // namespace hazsim
