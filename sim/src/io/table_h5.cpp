#include "hazsim/io/table_h5.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim {

namespace {

template <class T> T held_or_zero(const ExportValue& value) {
  const T* held = std::get_if<T>(&value);
  return held ? *held : T{};
}

void write_column(const h5::Node& group, const ExportColumn& column, std::size_t rows) {
  std::vector<std::uint8_t> present(rows, 1);
  switch (column.type) {
  case ExportType::integer: {
    std::vector<std::int64_t> values(rows);
    for (std::size_t row = 0; row < rows; ++row) {
      const ExportValue value = column.value(row);
      values[row] = held_or_zero<std::int64_t>(value);
      present[row] = std::holds_alternative<std::monostate>(value) ? 0 : 1;
    }
    group.write(column.name, values);
    break;
  }
  case ExportType::real: {
    std::vector<double> values(rows);
    for (std::size_t row = 0; row < rows; ++row) {
      const ExportValue value = column.value(row);
      values[row] = held_or_zero<double>(value);
      present[row] = std::holds_alternative<std::monostate>(value) ? 0 : 1;
    }
    group.write(column.name, values);
    break;
  }
  case ExportType::text: {
    std::vector<std::string> values(rows);
    for (std::size_t row = 0; row < rows; ++row) {
      const ExportValue value = column.value(row);
      values[row] = held_or_zero<std::string>(value);
      present[row] = std::holds_alternative<std::monostate>(value) ? 0 : 1;
    }
    group.write_strings(column.name, values);
    break;
  }
  }
  if (column.nullable) {
    group.write(column.name + "_present", present);
  }
}

} // namespace

void write_table_h5(const h5::Node& parent, const ExportTable& table) {
  const h5::Node group = parent.create_group(table.name);
  std::vector<std::string> names;
  for (const ExportColumn& column : table.columns) {
    names.push_back(column.name);
  }
  group.set_attribute("columns", fmt::format("{}", fmt::join(names, ",")));
  group.set_attribute("key", fmt::format("{}", fmt::join(table.key, ",")));
  for (const ExportColumn& column : table.columns) {
    write_column(group, column, table.rows);
  }
}

} // namespace hazsim
