#pragma once
//! \file table_csv.hpp
//! A table (table.hpp) as CSV: a header line of the column names, then one line per row, every
//! column. Text is quoted as RFC 4180 says when it needs it (csv_field.hpp), integers are decimal,
//! reals the shortest text that reads back as the same double (fmt's "{}": 0.1, 1e-06, 37.5), NULL
//! an empty field; lines end in LF. This is the one number format of every CSV hazsim writes.

#include "hazsim/io/table.hpp"

#include <ostream>
#include <string>

namespace hazsim {

void write_table_csv(std::ostream& out, const ExportTable& table);
std::string table_csv(const ExportTable& table);

} // namespace hazsim
