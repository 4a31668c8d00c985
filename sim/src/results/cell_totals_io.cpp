#include "hazsim/results/cell_totals_io.hpp"

#include "hazsim/scenario/experiment.hpp"

#include <algorithm>
#include <array>
#include <utility>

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

std::vector<std::uint64_t> paired_column(std::span<const CellTotals> totals, PairedCounts CellTotals::*pair,
                                         std::uint64_t PairedCounts::*field) {
  std::vector<std::uint64_t> values;
  for (const CellTotals& total : totals) {
    values.push_back(total.*pair.*field);
  }
  return values;
}

// The compared counts' datasets: the other cell is not a baseline, so its count is "only_other".
constexpr std::array<std::pair<const char*, std::uint64_t PairedCounts::*>, 4> kComparedFields{{
    {"compared_both", &PairedCounts::both},
    {"compared_only_cell", &PairedCounts::only_cell},
    {"compared_only_other", &PairedCounts::only_baseline},
    {"compared_neither", &PairedCounts::neither},
}};

// [cells × ExactSum::kDigits]: every cell's exact sum as its digits, least significant first.
std::vector<std::uint32_t> digits_column(std::span<const CellTotals> totals, ExactSum CellTotals::*field) {
  std::vector<std::uint32_t> values;
  values.reserve(totals.size() * ExactSum::kDigits);
  for (const CellTotals& total : totals) {
    const auto digits = (total.*field).digits();
    values.insert(values.end(), digits.begin(), digits.end());
  }
  return values;
}

std::vector<double> rounded_column(std::span<const CellTotals> totals, ExactSum CellTotals::*field) {
  std::vector<double> values;
  for (const CellTotals& total : totals) {
    values.push_back((total.*field).value());
  }
  return values;
}

// An exact sum from its digits when the group has them (the journal), else from the rounded sum
// (results.h5): exact enough to report, for value() gives that sum back.
std::vector<ExactSum> read_sums(const h5::Node& group, const std::string& name, std::size_t cells) {
  std::vector<ExactSum> sums(cells);
  if (group.has(name + "_digits")) {
    const auto digits = group.read_shaped<std::uint32_t>(name + "_digits", {cells, ExactSum::kDigits});
    for (std::size_t c = 0; c < cells; ++c) {
      sums[c] = ExactSum::from_digits(std::span(digits).subspan(c * ExactSum::kDigits, ExactSum::kDigits));
    }
    return sums;
  }
  const auto rounded = group.read_shaped<double>(name, {cells});
  for (std::size_t c = 0; c < cells; ++c) {
    sums[c].add(rounded[c]);
  }
  return sums;
}

} // namespace

CellTotalsFields CellTotalsFields::of(const Experiment& experiment) {
  const bool compared = std::any_of(experiment.comparisons().begin(), experiment.comparisons().end(),
                                    [](const CellComparison& comparison) { return !comparison.with_baseline; });
  return {experiment.scenario().hazard.has_closures(), compared};
}

void write_cell_totals(const h5::Node& group, std::span<const CellTotals> totals, CellTotalsFields fields) {
  group.write("runs", column(totals, &CellTotals::runs));
  group.write("successes", column(totals, &CellTotals::successes));
  group.write("hazard", column(totals, &CellTotals::hazard));
  group.write("step_cap", column(totals, &CellTotals::step_cap));
  group.write("stranded", column(totals, &CellTotals::stranded));
  group.write("steps", column(totals, &CellTotals::steps));
  group.write("replans", column(totals, &CellTotals::replans));
  group.write("time", rounded_column(totals, &CellTotals::time));
  group.write("path_length", rounded_column(totals, &CellTotals::path_length));
  if (fields.exact) {
    const std::vector<hsize_t> shape{totals.size(), ExactSum::kDigits};
    group.write("time_digits", digits_column(totals, &CellTotals::time), shape);
    group.write("path_length_digits", digits_column(totals, &CellTotals::path_length), shape);
  }
  group.write("both", paired_column(totals, &CellTotals::versus_baseline, &PairedCounts::both));
  group.write("only_cell", paired_column(totals, &CellTotals::versus_baseline, &PairedCounts::only_cell));
  group.write("only_baseline", paired_column(totals, &CellTotals::versus_baseline, &PairedCounts::only_baseline));
  group.write("neither", paired_column(totals, &CellTotals::versus_baseline, &PairedCounts::neither));
  if (fields.trapped) {
    group.write("trapped", column(totals, &CellTotals::trapped));
  }
  if (fields.compared) {
    for (const auto& [name, field] : kComparedFields) {
      group.write(name, paired_column(totals, &CellTotals::versus_compared, field));
    }
  }
}

std::vector<CellTotals> read_cell_totals(const h5::Node& group, std::size_t cells) {
  const auto counts = [&](const char* name) { return group.read_shaped<std::uint64_t>(name, {cells}); };
  const auto runs = counts("runs"), successes = counts("successes"), hazard = counts("hazard"),
             step_cap = counts("step_cap"), stranded = counts("stranded"), steps = counts("steps"),
             replans = counts("replans"), both = counts("both"), only_cell = counts("only_cell"), only_baseline = counts("only_baseline"),
             neither = counts("neither");
  const auto time = read_sums(group, "time", cells), path_length = read_sums(group, "path_length", cells);
  std::vector<CellTotals> totals(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    CellTotals& total = totals[c];
    total.runs = runs[c];
    total.successes = successes[c];
    total.hazard = hazard[c];
    total.step_cap = step_cap[c];
    total.stranded = stranded[c];
    total.steps = steps[c];
    total.replans = replans[c];
    total.time = time[c];
    total.path_length = path_length[c];
    total.versus_baseline = PairedCounts{both[c], only_cell[c], only_baseline[c], neither[c]};
  }
  if (group.has("trapped")) {
    const auto trapped = counts("trapped");
    for (std::size_t c = 0; c < cells; ++c) {
      totals[c].trapped = trapped[c];
    }
  }
  if (group.has(kComparedFields.front().first)) {
    for (const auto& [name, field] : kComparedFields) {
      const auto values = counts(name);
      for (std::size_t c = 0; c < cells; ++c) {
        totals[c].versus_compared.*field = values[c];
      }
    }
  }
  return totals;
}

} // namespace hazsim
