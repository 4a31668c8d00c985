#include "hazsim/results/export_csv.hpp"

#include "hazsim/io/csv_field.hpp"

#include <fmt/format.h>

namespace hazsim {

namespace {

struct CsvValue {
  std::string operator()(std::monostate) const { return ""; }
  std::string operator()(std::int64_t value) const { return fmt::format("{}", value); }
  std::string operator()(double value) const { return fmt::format("{}", value); }
  std::string operator()(std::string_view value) const { return csv_field(value); }
};

} // namespace

void write_export_csv(std::ostream& out, const ExportTable& table) {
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

} // namespace hazsim
