#include "hazsim/results/run_records_table.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/results_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// A [runs, cells] dataset of `group` in row order cell · runs + run.
template <class T> std::vector<T> cell_major(const h5::Node& group, const char* name, hsize_t runs, hsize_t cells) {
  const std::vector<T> stored = group.read_shaped<T>(name, {runs, cells});
  std::vector<T> rows(stored.size());
  for (hsize_t r = 0; r < runs; ++r) {
    for (hsize_t c = 0; c < cells; ++c) {
      rows[c * runs + r] = stored[r * cells + c];
    }
  }
  return rows;
}

// Fails at the first row whose value is bad(value, row), saying `what` is wrong with it.
template <class T, class Bad>
void check_rows(const h5::Node& group, const char* name, const std::vector<T>& rows, std::uint64_t runs, Bad bad,
                const char* what) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (bad(rows[i], i)) {
      group.fail(name, fmt::format("run {}, cell {}: {}", i % runs, i / runs, what));
    }
  }
}

std::vector<std::string> split_names(const std::string& list) {
  std::vector<std::string> names;
  std::istringstream stream(list);
  for (std::string name; std::getline(stream, name, ',');) {
    names.push_back(name);
  }
  return names;
}

void read_metrics(const h5::Node& runs, RunRecordsTable& table) {
  if (!runs.has("metrics")) {
    return; // no planner of the sweep declares metrics
  }
  const h5::Node metrics = runs.group("metrics");
  for (std::size_t c = 0; c < table.cell_count(); ++c) {
    if (!metrics.has(std::to_string(c))) {
      continue;
    }
    const h5::Node cell_metrics = metrics.group(std::to_string(c));
    for (const std::string& name : split_names(cell_metrics.string_attribute("names"))) {
      auto column = std::find_if(table.metrics.begin(), table.metrics.end(),
                                 [&](const RunMetricColumn& m) { return m.name == name; });
      if (column == table.metrics.end()) {
        table.metrics.push_back({name, std::vector<double>(table.row_count(), std::numeric_limits<double>::quiet_NaN()),
                                 std::vector<std::uint8_t>(table.row_count(), 0)});
        column = table.metrics.end() - 1;
      }
      // Checks shape and finiteness, as read_metric_column does, in the file already open.
      const std::vector<double> values = read_metric_values(cell_metrics, c, table.cell_planner[c], name, table.runs);
      std::copy(values.begin(), values.end(), column->values.begin() + static_cast<std::ptrdiff_t>(c * table.runs));
      std::fill_n(column->present.begin() + static_cast<std::ptrdiff_t>(c * table.runs), table.runs, 1);
    }
  }
}

} // namespace

RunRecordsTable read_run_records(const fs::path& results) {
  const FinishedResults finished = read_finished_results(results);
  if (finished.records != "all") {
    throw InputError(results.string(), "records",
                     "the file has no per-run records (records \"none\"): only its per-cell summary");
  }
  RunRecordsTable table;
  table.cell_planner = finished.planner;
  table.cell_planner_name = finished.planner_name;
  table.cell_modality = finished.modality;
  table.cell_tau = finished.tau;
  table.runs = finished.runs;
  const h5::Node file = h5::Node::open_file(results);
  table.vertex_ids = file.group("map").read_strings("id");
  const h5::Node runs = file.group("runs");
  const hsize_t run_count = finished.runs;
  const hsize_t cells = table.cell_count();
  const std::size_t vertices = table.vertex_ids.size();
  table.start = runs.read_shaped<std::uint32_t>("start", {run_count});
  for (std::size_t r = 0; r < table.start.size(); ++r) {
    if (table.start[r] >= vertices) {
      runs.fail("start", fmt::format("run {}: vertex {} is outside map/id ({} vertices)", r, table.start[r], vertices));
    }
  }
  table.success = cell_major<std::uint8_t>(runs, "success", run_count, cells);
  table.end = cell_major<std::uint8_t>(runs, "end", run_count, cells);
  table.steps = cell_major<std::uint32_t>(runs, "steps", run_count, cells);
  table.replans = cell_major<std::uint32_t>(runs, "replans", run_count, cells);
  table.final_vertex = cell_major<std::uint32_t>(runs, "final_vertex", run_count, cells);
  table.time = cell_major<double>(runs, "time", run_count, cells);
  table.path_length = cell_major<double>(runs, "path_length", run_count, cells);
  check_rows(runs, "end", table.end, table.runs, [](std::uint8_t end, std::size_t) { return !is_end_code(end); },
             "not an end code (0..4, or 255 for a run the cell skipped)");
  check_rows(runs, "success", table.success, table.runs,
             [&](std::uint8_t success, std::size_t i) { return success != (table.end[i] == 0 ? 1 : 0); },
             "the success flag disagrees with the end code (success is end = exit)");
  check_rows(runs, "final_vertex", table.final_vertex, table.runs,
             [&](std::uint32_t v, std::size_t) { return v >= vertices; }, "a vertex outside map/id");
  const auto negative_or_not_finite = [](double value, std::size_t) { return !std::isfinite(value) || value < 0; };
  check_rows(runs, "time", table.time, table.runs, negative_or_not_finite, "not a finite number ≥ 0");
  check_rows(runs, "path_length", table.path_length, table.runs, negative_or_not_finite, "not a finite number ≥ 0");
  read_metrics(runs, table);
  return table;
}

} // namespace hazsim
