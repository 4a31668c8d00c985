#include "hazsim/results/metric_columns_io.hpp"

#include "hazsim/engine/metric_row.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <string>

namespace hazsim {
namespace {

constexpr const char* kGroup = "metrics";

const std::vector<MetricSpec>& metrics_of(const Experiment& experiment, std::size_t cell) {
  return experiment.scenario().planners[experiment.cells()[cell].planner].metrics;
}

bool any_metrics(const Experiment& experiment) { return MetricRow::of(experiment).width() > 0; }

// `metrics/<cell>` under `runs`.
h5::Node cell_group(const h5::Node& runs, std::size_t cell) {
  return runs.group(kGroup).group(std::to_string(cell));
}

// The groups of every cell with metrics, with their attributes.
void create_groups(const h5::Node& runs, const Experiment& experiment) {
  if (!any_metrics(experiment)) {
    return;
  }
  const h5::Node metrics = runs.create_group(kGroup);
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const std::vector<MetricSpec>& specs = metrics_of(experiment, c);
    if (specs.empty()) {
      continue;
    }
    std::vector<std::string> names;
    for (const MetricSpec& spec : specs) {
      names.push_back(spec.name);
    }
    const h5::Node group = metrics.create_group(std::to_string(c));
    group.set_attribute("planner", experiment.scenario().planners[experiment.cells()[c].planner].label);
    group.set_attribute("names", fmt::format("{}", fmt::join(names, ",")));
  }
}

// Column k of cell c in the block's rows.
std::vector<double> column(const RunBlock& block, const MetricRow& row, std::size_t cell, std::size_t k) {
  std::vector<double> values(block.runs);
  for (std::uint64_t r = 0; r < block.runs; ++r) {
    values[r] = block.metrics[r * row.width() + row.offset[cell] + k];
  }
  return values;
}

// Calls visit(group, name, values) for every metric column of the block.
template <class Visit> void for_each_column(const h5::Node& runs, const Experiment& experiment, const RunBlock& block,
                                            Visit visit) {
  const MetricRow row = MetricRow::of(experiment);
  if (block.metrics.size() != block.runs * row.width()) {
    throw std::logic_error(fmt::format("metric rows: {} values for {} runs of width {}", block.metrics.size(),
                                       block.runs, row.width()));
  }
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const std::vector<MetricSpec>& specs = metrics_of(experiment, c);
    for (std::size_t k = 0; k < specs.size(); ++k) {
      visit(cell_group(runs, c), specs[k].name, column(block, row, c, k));
    }
  }
}

} // namespace

void create_metric_columns(const h5::Node& runs, const Experiment& experiment, hsize_t chunk_rows) {
  create_groups(runs, experiment);
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    for (const MetricSpec& spec : metrics_of(experiment, c)) {
      cell_group(runs, c).create_growable<double>(spec.name, {}, chunk_rows);
    }
  }
}

void append_metric_columns(const h5::Node& runs, const Experiment& experiment, const RunBlock& block) {
  for_each_column(runs, experiment, block, [](const h5::Node& group, const std::string& name,
                                              const std::vector<double>& values) {
    group.append_rows<double>(name, values);
  });
}

void write_metric_columns(const h5::Node& runs, const Experiment& experiment, const RunBlock& block) {
  create_groups(runs, experiment);
  for_each_column(runs, experiment, block, [](const h5::Node& group, const std::string& name,
                                              const std::vector<double>& values) { group.write(name, values); });
}

std::vector<double> read_metric_rows(const h5::Node& runs, const Experiment& experiment, std::uint64_t run_count) {
  const MetricRow row = MetricRow::of(experiment);
  std::vector<double> rows(run_count * row.width());
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const std::vector<MetricSpec>& specs = metrics_of(experiment, c);
    for (std::size_t k = 0; k < specs.size(); ++k) {
      const std::vector<double> values = cell_group(runs, c).read_shaped<double>(specs[k].name, {run_count});
      for (std::uint64_t r = 0; r < run_count; ++r) {
        rows[r * row.width() + row.offset[c] + k] = values[r];
      }
    }
  }
  return rows;
}

std::vector<double> read_metric_column(const std::filesystem::path& results, std::size_t cell,
                                       std::string_view metric) {
  const h5::Node file = h5::open_layout(results, kResultsFiletype, kResultsVersion);
  if (file.string_attribute("records") != "all") {
    file.fail("records", "holds no runs (records \"none\"), so no metric columns");
  }
  const std::int64_t runs = file.int_attribute("runs");
  const std::vector<std::string> planners = file.group("cells").read_strings("planner");
  if (cell >= planners.size()) {
    file.fail("cells", fmt::format("has {} cells, no cell {}", planners.size(), cell));
  }
  const h5::Node run_group = file.group("runs");
  const std::string name = std::to_string(cell);
  if (!run_group.has(kGroup) || !run_group.group(kGroup).has(name)) {
    run_group.fail(kGroup, fmt::format("cell {} (planner '{}') has no metrics: its planner declares none", cell,
                                       planners[cell]));
  }
  return read_metric_values(run_group.group(kGroup).group(name), cell, planners[cell], metric,
                            static_cast<std::uint64_t>(std::max<std::int64_t>(runs, 0)));
}

std::vector<double> read_metric_values(const h5::Node& group, std::size_t cell, const std::string& planner,
                                       std::string_view metric, std::uint64_t runs) {
  if (!group.has(metric)) {
    group.fail(metric, fmt::format("cell {} (planner '{}') has no metric '{}' (its metrics: {})", cell, planner,
                                   metric, group.string_attribute("names")));
  }
  const std::vector<double> values = group.read_shaped<double>(metric, {static_cast<hsize_t>(runs)});
  for (std::size_t r = 0; r < values.size(); ++r) {
    if (!std::isfinite(values[r])) {
      group.fail(metric, fmt::format("run {}: {} is not a finite number", r, values[r]));
    }
  }
  return values;
}

} // namespace hazsim
