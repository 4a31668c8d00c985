#include "hazsim/engine/block_totals.hpp"

#include "hazsim/scenario/experiment.hpp"

#include <optional>

namespace hazsim {

void add_block_totals(const Experiment& experiment, const RunBlock& block, std::vector<CellTotals>& totals) {
  const std::size_t cells = block.cells;
  std::vector<std::optional<std::size_t>> baseline(cells), compared(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    baseline[c] = experiment.baseline_cell(c);
    compared[c] = experiment.compared_cell(c);
  }
  for (std::uint64_t r = 0; r < block.runs; ++r) {
    const MissionRecord* row = block.records.data() + r * cells;
    for (std::size_t c = 0; c < cells; ++c) {
      const MissionRecord& record = row[c];
      if (record.skipped()) { // a precision sweep's cell that had met its target: not a run of it
        continue;
      }
      CellTotals& total = totals[c];
      ++total.runs;
      total.successes += record.success() ? 1 : 0;
      total.hazard += record.end == MissionEnd::hazard ? 1 : 0;
      total.step_cap += record.end == MissionEnd::step_cap ? 1 : 0;
      total.stranded += record.end == MissionEnd::stranded ? 1 : 0;
      total.trapped += record.end == MissionEnd::trapped ? 1 : 0;
      total.steps += record.steps;
      total.replans += record.replans;
      total.time.add(record.time);
      total.path_length.add(record.path_length);
      if (baseline[c] && !row[*baseline[c]].skipped()) {
        total.versus_baseline.add(record.success(), row[*baseline[c]].success());
      }
      if (compared[c] && !row[*compared[c]].skipped()) {
        total.versus_compared.add(record.success(), row[*compared[c]].success());
      }
    }
  }
}

CellTotals& CellTotals::operator+=(const CellTotals& other) {
  runs += other.runs;
  successes += other.successes;
  hazard += other.hazard;
  step_cap += other.step_cap;
  stranded += other.stranded;
  steps += other.steps;
  replans += other.replans;
  time += other.time;
  path_length += other.path_length;
  versus_baseline += other.versus_baseline;
  trapped += other.trapped;
  versus_compared += other.versus_compared;
  return *this;
}

void add_totals(std::span<const CellTotals> block, std::vector<CellTotals>& totals) {
  for (std::size_t c = 0; c < totals.size(); ++c) {
    totals[c] += block[c];
  }
}

void count_missions_and_replans(SweepOutcome& outcome) {
  outcome.missions = 0;
  outcome.replans = 0;
  for (const CellTotals& total : outcome.totals) {
    outcome.missions += total.runs;
    outcome.replans += total.replans;
  }
}

} // namespace hazsim
