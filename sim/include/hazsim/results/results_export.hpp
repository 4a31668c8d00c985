#pragma once
//! \file results_export.hpp
//! A finished results.h5 as tables for other tools (`hazsim export`): `records`, every run's record
//! one row per (cell, run), and `summary`, summary.csv's rows (export_table.hpp has the columns),
//! as CSV (export_csv.hpp) or as one SQLite database (export_sqlite.hpp).
//!   - CSV: `out` holds the records and `<stem>-summary<extension>` beside it the summary
//!     (`iros22.csv` → `iros22-summary.csv`; summary_csv_path).
//!   - SQLite: the database `out` holds both tables.
//!   - HDF5: the file `out` (`hazsim-export`, version 1) holds both as groups (io/table_h5.hpp).
//! With `summary_only`, the summary alone: the CSV file `out` itself, or a database with the table
//! `summary` only — the one export of a results.h5 with records "none", which has no records.
//! Everything is read before anything is written; every file is written under a temporary name and
//! renamed into place when whole (both CSV files once both are written), and the directory of
//! `out` must exist: a bad request leaves no output at all.

#include <cstddef>
#include <filesystem>
#include <vector>

namespace hazsim {

enum class ExportFormat { csv, sqlite, h5 };

struct ExportRequest {
  std::filesystem::path results; //!< a results.h5
  ExportFormat format = ExportFormat::csv;
  std::filesystem::path out;
  bool summary_only = false;
};

struct ExportOutcome {
  std::vector<std::filesystem::path> files; //!< what was written, records first
  std::size_t record_rows = 0;              //!< cells × runs (0 with summary_only)
  std::size_t summary_rows = 0;             //!< cells
};

//! Where the CSV export puts the summary beside the records file `out`.
std::filesystem::path summary_csv_path(const std::filesystem::path& out);

//! Exports as `request` says. InputError naming the file for a results.h5 that cannot be read, for
//! records "none" without summary_only, and for a directory of `out` that does not exist.
ExportOutcome export_results(const ExportRequest& request);

} // namespace hazsim
