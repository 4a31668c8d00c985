#include "hazsim/results/export_table.hpp"

#include "hazsim/engine/mission.hpp"

namespace hazsim {

namespace {

ExportColumn integer(std::string name, std::function<std::int64_t(std::size_t)> value) {
  return {std::move(name), ExportType::integer, false, [value](std::size_t row) { return ExportValue(value(row)); }};
}

ExportColumn real(std::string name, std::function<double(std::size_t)> value) {
  return {std::move(name), ExportType::real, false, [value](std::size_t row) { return ExportValue(value(row)); }};
}

ExportColumn text(std::string name, std::function<std::string_view(std::size_t)> value) {
  return {std::move(name), ExportType::text, false, [value](std::size_t row) { return ExportValue(value(row)); }};
}

} // namespace

ExportTable records_export_table(const RunRecordsTable& t) {
  const std::uint64_t runs = t.runs;
  const auto cell = [runs](std::size_t row) { return row / runs; };
  const auto run = [runs](std::size_t row) { return row % runs; };
  ExportTable table{"records", t.row_count(), {}, {"cell", "run"}};
  table.columns = {
      integer("cell", [=](std::size_t row) { return static_cast<std::int64_t>(cell(row)); }),
      text("planner", [&t, cell](std::size_t row) { return std::string_view(t.cell_planner[cell(row)]); }),
      text("planner_name", [&t, cell](std::size_t row) { return std::string_view(t.cell_planner_name[cell(row)]); }),
      text("modality", [&t, cell](std::size_t row) { return std::string_view(t.cell_modality[cell(row)]); }),
      integer("tau", [&t, cell](std::size_t row) { return t.cell_tau[cell(row)]; }),
      integer("run", [=](std::size_t row) { return static_cast<std::int64_t>(run(row)); }),
      text("start", [&t, run](std::size_t row) { return std::string_view(t.vertex_ids[t.start[run(row)]]); }),
      integer("success", [&t](std::size_t row) { return t.success[row]; }),
      text("end", [&t](std::size_t row) { return mission_end_name(static_cast<MissionEnd>(t.end[row])); }),
      integer("steps", [&t](std::size_t row) { return t.steps[row]; }),
      integer("replans", [&t](std::size_t row) { return t.replans[row]; }),
      real("time", [&t](std::size_t row) { return t.time[row]; }),
      real("path_length", [&t](std::size_t row) { return t.path_length[row]; }),
      text("final_vertex", [&t](std::size_t row) { return std::string_view(t.vertex_ids[t.final_vertex[row]]); }),
  };
  for (const RunMetricColumn& metric : t.metrics) {
    // Prefixed: a metric named like a record field ("steps") must not clash with it.
    table.columns.push_back({"metric_" + metric.name, ExportType::real, true, [&metric](std::size_t row) {
                               return metric.present[row] ? ExportValue(metric.values[row]) : ExportValue();
                             }});
  }
  return table;
}

ExportTable summary_export_table(const std::vector<CellSummary>& cells, const std::string& vision_source) {
  ExportTable table{"summary", cells.size(), {}, {"planner", "modality", "tau"}};
  table.columns = {
      text("planner", [&cells](std::size_t row) { return std::string_view(cells[row].planner); }),
      text("modality", [&cells](std::size_t row) { return std::string_view(cells[row].modality); }),
      integer("tau", [&cells](std::size_t row) { return cells[row].tau; }),
      integer("runs", [&cells](std::size_t row) { return static_cast<std::int64_t>(cells[row].totals.runs); }),
      integer("successes", [&cells](std::size_t row) { return static_cast<std::int64_t>(cells[row].totals.successes); }),
      real("rate", [&cells](std::size_t row) { return cells[row].rate; }),
      real("ci_low", [&cells](std::size_t row) { return cells[row].interval.low; }),
      real("ci_high", [&cells](std::size_t row) { return cells[row].interval.high; }),
      text("vision_source", [&vision_source](std::size_t) { return std::string_view(vision_source); }),
  };
  return table;
}

} // namespace hazsim
