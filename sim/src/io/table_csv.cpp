#include "hazsim/io/table_csv.hpp"

#include "hazsim/io/csv_field.hpp"

#include <fmt/format.h>

#include <sstream>

namespace hazsim {

namespace {

struct CsvValue {
  std::string operator()(std::monostate) const { return ""; }
  std::string operator()(std::int64_t value) const { return fmt::format("{}", value); }
  std::string operator()(double value) const { return fmt::format("{}", value); }
  std::string operator()(const std::string& value) const { return csv_field(value); }
};

} // namespace

void write_table_csv(std::ostream& out, const ExportTable& table) {
  std::string line;
  for (const ExportColumn& column : table.columns) {
    if (!line.empty()) {
      line += ',';
    }
    line += csv_field(column.name);
  }
  out << line << '\n';
  for (std::size_t row = 0; row < table.rows; ++row) {
    line.clear();
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (c > 0) {
        line += ',';
      }
      line += std::visit(CsvValue{}, table.columns[c].value(row));
    }
    out << line << '\n';
  }
}

std::string table_csv(const ExportTable& table) {
  std::ostringstream out;
  write_table_csv(out, table);
  return out.str();
}

} // namespace hazsim
