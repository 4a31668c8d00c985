// Reading a finished results.h5 into columns for pandas: the very tables `hazsim export` writes
// (results/export_table.hpp), so that Results.records() and the exported CSV or SQLite hold the
// same columns and values. Integer columns become int64 arrays, real ones float64 (NaN where a
// metric is NULL), text ones lists of str.

#include "bindings.hpp"

#include "hazsim/results/export_table.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/results/run_records_table.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl/filesystem.h>

#include <limits>

namespace hazsim::python {
namespace {

py::dict columns(const ExportTable& table) {
  py::dict result;
  const auto rows = static_cast<py::ssize_t>(table.rows);
  for (const ExportColumn& column : table.columns) {
    if (column.type == ExportType::text) {
      py::list values;
      for (std::size_t row = 0; row < table.rows; ++row) {
        values.append(py::str(std::get<std::string>(column.value(row))));
      }
      result[py::str(column.name)] = values;
    } else if (column.type == ExportType::integer && !column.nullable) {
      py::array_t<std::int64_t> values(rows);
      for (std::size_t row = 0; row < table.rows; ++row) {
        values.mutable_data()[row] = std::get<std::int64_t>(column.value(row));
      }
      result[py::str(column.name)] = values;
    } else {
      py::array_t<double> values(rows);
      for (std::size_t row = 0; row < table.rows; ++row) {
        const ExportValue value = column.value(row);
        values.mutable_data()[row] = std::holds_alternative<double>(value)           ? std::get<double>(value)
                                     : std::holds_alternative<std::int64_t>(value) ? static_cast<double>(
                                                                                         std::get<std::int64_t>(value))
                                                                                   : std::numeric_limits<double>::quiet_NaN();
      }
      result[py::str(column.name)] = values;
    }
  }
  return result;
}

} // namespace

void bind_results(py::module_& module) {
  module.def(
      "_read_run_records",
      [](const std::filesystem::path& results) {
        const RunRecordsTable records = read_run_records(results);
        return columns(records_export_table(records));
      },
      py::arg("results"), "the `records` table of hazsim export, as columns");
  module.def(
      "_read_summary",
      [](const std::filesystem::path& results) {
        const FinishedResults finished = read_finished_results(results);
        return columns(summary_table(cell_summaries(finished), finished.vision_source));
      },
      py::arg("results"), "the `summary` table of hazsim export, as columns");
}

} // namespace hazsim::python
