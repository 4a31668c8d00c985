#include "hazsim/results/export_table.hpp"

#include "hazsim/engine/mission.hpp"

namespace hazsim {


ExportTable records_export_table(const RunRecordsTable& t) {
  const std::uint64_t runs = t.runs;
  const auto cell = [runs](std::size_t row) { return row / runs; };
  const auto run = [runs](std::size_t row) { return row % runs; };
  ExportTable table{"records", t.row_count(), {}, {"cell", "run"}};
  table.columns = {
      integer_column("cell", [=](std::size_t row) { return static_cast<std::int64_t>(cell(row)); }),
      text_column("planner", [&t, cell](std::size_t row) { return std::string(t.cell_planner[cell(row)]); }),
      text_column("planner_name", [&t, cell](std::size_t row) { return std::string(t.cell_planner_name[cell(row)]); }),
      text_column("modality", [&t, cell](std::size_t row) { return std::string(t.cell_modality[cell(row)]); }),
      integer_column("tau", [&t, cell](std::size_t row) { return t.cell_tau[cell(row)]; }),
      integer_column("run", [=](std::size_t row) { return static_cast<std::int64_t>(run(row)); }),
      text_column("start", [&t, run](std::size_t row) { return std::string(t.vertex_ids[t.start[run(row)]]); }),
      integer_column("success", [&t](std::size_t row) { return t.success[row]; }),
      text_column("end", [&t](std::size_t row) { return std::string(mission_end_name(static_cast<MissionEnd>(t.end[row]))); }),
      integer_column("steps", [&t](std::size_t row) { return t.steps[row]; }),
      integer_column("replans", [&t](std::size_t row) { return t.replans[row]; }),
      real_column("time", [&t](std::size_t row) { return t.time[row]; }),
      real_column("path_length", [&t](std::size_t row) { return t.path_length[row]; }),
      text_column("final_vertex", [&t](std::size_t row) { return std::string(t.vertex_ids[t.final_vertex[row]]); }),
  };
  for (const RunMetricColumn& metric : t.metrics) {
    // Prefixed: a metric named like a record field ("steps") must not clash with it.
    table.columns.push_back(optional_real_column("metric_" + metric.name, [&metric](std::size_t row) {
      return metric.present[row] ? std::optional<double>(metric.values[row]) : std::nullopt;
    }));
  }
  return table;
}

} // namespace hazsim
