#pragma once
//! \file export_csv.hpp
//! An export table (export_table.hpp) as CSV: a header line of the column names, then one line per
//! row. Text is quoted as RFC 4180 says when it needs it (io/csv_field.hpp), integers are decimal,
//! reals the shortest text that reads back as the same double (fmt's "{}": 0.1, 1e-06, 37.5), NULL
//! an empty field; lines end in LF, as summary.csv's do.

#include "hazsim/results/export_table.hpp"

#include <ostream>

namespace hazsim {

void write_export_csv(std::ostream& out, const ExportTable& table);

} // namespace hazsim
