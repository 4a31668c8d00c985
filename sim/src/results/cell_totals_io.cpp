#include "hazsim/results/cell_totals_io.hpp"

namespace hazsim {
namespace {

template <class Field>
std::vector<Field> column(std::span<const CellTotals> totals, Field CellTotals::*field) {
  std::vector<Field> values;
  for (const CellTotals& total : totals) {
    values.push_back(total.*field);
  }
  return values;
}

std::vector<std::uint64_t> paired_column(std::span<const CellTotals> totals, std::uint64_t PairedCounts::*field) {
  std::vector<std::uint64_t> values;
  for (const CellTotals& total : totals) {
    values.push_back(total.versus_baseline.*field);
  }
  return values;
}

} // namespace

void write_cell_totals(const h5::Node& group, std::span<const CellTotals> totals, bool with_trapped) {
  group.write("runs", column(totals, &CellTotals::runs));
  group.write("successes", column(totals, &CellTotals::successes));
  group.write("hazard", column(totals, &CellTotals::hazard));
  group.write("step_cap", column(totals, &CellTotals::step_cap));
  group.write("stranded", column(totals, &CellTotals::stranded));
  group.write("steps", column(totals, &CellTotals::steps));
  group.write("replans", column(totals, &CellTotals::replans));
  group.write("time", column(totals, &CellTotals::time));
  group.write("path_length", column(totals, &CellTotals::path_length));
  group.write("both", paired_column(totals, &PairedCounts::both));
  group.write("only_cell", paired_column(totals, &PairedCounts::only_cell));
  group.write("only_baseline", paired_column(totals, &PairedCounts::only_baseline));
  group.write("neither", paired_column(totals, &PairedCounts::neither));
  if (with_trapped) {
    group.write("trapped", column(totals, &CellTotals::trapped));
  }
}

std::vector<CellTotals> read_cell_totals(const h5::Node& group, std::size_t cells) {
  const auto counts = [&](const char* name) { return group.read_shaped<std::uint64_t>(name, {cells}); };
  const auto sums = [&](const char* name) { return group.read_shaped<double>(name, {cells}); };
  const auto runs = counts("runs"), successes = counts("successes"), hazard = counts("hazard"),
             step_cap = counts("step_cap"), stranded = counts("stranded"), steps = counts("steps"),
             replans = counts("replans"), both = counts("both"), only_cell = counts("only_cell"), only_baseline = counts("only_baseline"),
             neither = counts("neither");
  const auto time = sums("time"), path_length = sums("path_length");
  std::vector<CellTotals> totals(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    totals[c] = CellTotals{runs[c],    successes[c], hazard[c],      step_cap[c],
                           stranded[c], steps[c],    replans[c],     time[c],
                           path_length[c], PairedCounts{both[c], only_cell[c], only_baseline[c], neither[c]}};
  }
  if (group.has("trapped")) {
    const auto trapped = counts("trapped");
    for (std::size_t c = 0; c < cells; ++c) {
      totals[c].trapped = trapped[c];
    }
  }
  return totals;
}

} // namespace hazsim
