#pragma once
//! \file table_h5.hpp
//! A table (table.hpp) as an HDF5 group: one dataset per column, named as the column and in its
//! order (attribute `@columns`, comma-separated; `@key`, the key columns), int64, float64 or text,
//! every value exact. A column that may hold NULL has a uint8 dataset `<name>_present` beside it (0
//! where NULL; the value there is 0), so that no NaN stands for a missing value.

#include "hazsim/io/h5.hpp"
#include "hazsim/io/table.hpp"

namespace hazsim {

//! Writes `table` as the group `table.name` of `parent`.
void write_table_h5(const h5::Node& parent, const ExportTable& table);

} // namespace hazsim
