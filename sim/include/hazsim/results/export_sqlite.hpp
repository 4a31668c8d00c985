#pragma once
//! \file export_sqlite.hpp
//! Export tables (export_table.hpp) as one SQLite database, through SQLite's C API: each table
//! with typed columns (INTEGER, REAL, TEXT; NOT NULL except a metric column) and its PRIMARY KEY,
//! all created and filled in one transaction in a temporary file beside the destination, which is
//! renamed into place when complete (io/atomic_file.hpp): the database appears whole or not at all.
//! Identifiers are double-quoted in the schema, since `end` is an SQL keyword (write "end" in a
//! query too).

#include "hazsim/results/export_table.hpp"

#include <filesystem>
#include <vector>

namespace hazsim {

//! Writes `tables` into a new database at `destination` (replacing a file there); an InputError
//! naming the destination when SQLite cannot write it.
void write_export_sqlite(const std::filesystem::path& destination, const std::vector<const ExportTable*>& tables);

} // namespace hazsim
