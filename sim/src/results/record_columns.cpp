#include "hazsim/results/record_columns.hpp"

namespace hazsim {

RecordColumns RecordColumns::of(std::span<const MissionRecord> records) {
  RecordColumns columns;
  const std::size_t n = records.size();
  columns.success.resize(n);
  columns.end.resize(n);
  columns.steps.resize(n);
  columns.replans.resize(n);
  columns.final_vertex.resize(n);
  columns.time.resize(n);
  columns.path_length.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const MissionRecord& record = records[i];
    columns.success[i] = record.success() ? 1 : 0;
    columns.end[i] = static_cast<std::uint8_t>(record.end);
    columns.steps[i] = record.steps;
    columns.replans[i] = record.replans;
    columns.final_vertex[i] = record.final_vertex;
    columns.time[i] = record.time;
    columns.path_length[i] = record.path_length;
  }
  return columns;
}

} // namespace hazsim
