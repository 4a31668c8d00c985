#include "hazsim/results/results_file.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/results/cell_totals_io.hpp"
#include "hazsim/io/provenance.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/record_columns.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/scenario/scenario_keys.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/perception/cache_sources.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <limits>

namespace hazsim {
namespace fs = std::filesystem;

namespace {
// Chunks of about 64 KiB of the widest record field (8 bytes × cells).
hsize_t chunk_rows(std::size_t cells, std::uint64_t runs) {
  const hsize_t rows = std::max<hsize_t>(1, 8192 / std::max<std::size_t>(cells, 1));
  return std::min<hsize_t>(rows, std::max<std::uint64_t>(runs, 1));
}
} // namespace

ResultsWriter::ResultsWriter(const fs::path& destination, const Experiment& experiment)
    : experiment_(experiment), output_(destination) {
  file_.emplace(h5::Node::create_file(output_.temporary_path()));
  write_metadata();
  write_map();
  if (experiment.scenario().records == RecordsMode::none) {
    return; // per-cell results only
  }
  const std::size_t cells = experiment.cells().size();
  const hsize_t chunk = chunk_rows(cells, experiment.scenario().runs);
  chunk_rows_ = chunk;
  waiting_.cells = cells;
  const h5::Node runs = file_->create_group("runs");
  runs.create_growable<std::uint32_t>("start", {}, chunk);
  runs.create_growable<std::uint8_t>("success", {cells}, chunk);
  runs.create_growable<std::uint8_t>("end", {cells}, chunk);
  runs.set_attribute("end_names", experiment.scenario().hazard.has_closures() ? "exit,hazard,step-cap,stranded,trapped"
                                                                               : "exit,hazard,step-cap,stranded");
  runs.create_growable<std::uint32_t>("steps", {cells}, chunk);
  runs.create_growable<std::uint32_t>("replans", {cells}, chunk);
  runs.create_growable<double>("time", {cells}, chunk);
  runs.create_growable<double>("path_length", {cells}, chunk);
  runs.create_growable<std::uint32_t>("final_vertex", {cells}, chunk);
  // A metric column is one value per run: chunks of 64 KiB.
  create_metric_columns(runs, experiment, std::min<hsize_t>(8192, std::max<std::uint64_t>(experiment.scenario().runs, 1)));
}

void ResultsWriter::write_metadata() const {
  const h5::Node& root = *file_;
  const Scenario& scenario = experiment_.scenario();
  const PerceptionInputs& inputs = experiment_.inputs();
  h5::stamp_layout(root, kResultsFiletype, kResultsVersion);
  write_provenance(root, Provenance{inputs.dataset->source_sha256(),
                                    inputs.language ? inputs.language->provenance.embeddings_sha256 : "",
                                    std::string(build_info().git_revision), sweep_inputs_key(experiment_)});
  root.set_attribute("hazsim_version", std::string(build_info().version));
  root.set_attribute("scenario_name", scenario.name);
  root.set_attribute("scenario_file", paths::portable(scenario.file));
  root.set_attribute("scenario_sha256", sha256_bytes(scenario.text));
  root.set_attribute("scenario_text", scenario.text);
  root.set_attribute("scenario_resolved", resolved_scenario_json(scenario));
  for (const ScenarioKey& key : scenario_keys()) { // @seed, @runs, @records, @sensing_range, @prior
    if (key.recorded) {
      const nlohmann::ordered_json value = key.resolved(scenario);
      if (value.is_string()) {
        root.set_attribute(key.name, value.get<std::string>());
      } else {
        root.set_attribute(key.name, value.get<std::int64_t>());
      }
    }
  }
  root.set_attribute("length_unit", length_unit(scenario));
  root.set_attribute("time_unit", time_unit(scenario));
  root.set_attribute("dataset_file", paths::portable(inputs.dataset_file));
  CacheSources sources; // only the caches the cells need were read
  if (inputs.vision) {
    describe_vision_cache(sources, *inputs.vision, inputs.vision_file);
  }
  if (inputs.language) {
    describe_language_cache(sources, *inputs.language, inputs.language_file);
  }
  if (inputs.tempering) {
    describe_tempering(sources, *inputs.tempering, inputs.tempering_file);
  }
  write_cache_sources(root, sources);
  root.set_attribute("vision_is_surrogate", static_cast<std::int64_t>(experiment_.vision_is_surrogate() ? 1 : 0));
}

void ResultsWriter::write_map() const {
  const Graph& graph = experiment_.graph();
  const Scenario& scenario = experiment_.scenario();
  const h5::Node map = file_->create_group("map");
  map.set_attribute("directed", static_cast<std::int64_t>(graph.directed() ? 1 : 0));
  map.set_attribute("source", scenario.map_source);
  std::vector<std::string> ids;
  std::vector<double> x, y;
  std::vector<std::uint8_t> positioned, exit;
  for (const Vertex& vertex : graph.vertices()) {
    ids.push_back(vertex.id);
    x.push_back(vertex.has_position ? vertex.x : 0.0); // 0 where has_position is 0: no NaN in results
    y.push_back(vertex.has_position ? vertex.y : 0.0);
    positioned.push_back(vertex.has_position ? 1 : 0);
    exit.push_back(vertex.exit ? 1 : 0);
  }
  map.write_strings("id", ids);
  map.write("x", x);
  map.write("y", y);
  map.write("has_position", positioned);
  map.write("exit", exit);
  map.write("segment", scenario.segment_of_vertex);
  std::vector<std::uint32_t> source, target;
  std::vector<double> length;
  for (const Link& link : graph.links()) {
    source.push_back(link.source);
    target.push_back(link.target);
    length.push_back(graph.link_length(link));
  }
  map.write("link_source", source);
  map.write("link_target", target);
  map.write("link_length", length);
  // Only on maps that have them, so that every other results file keeps its datasets.
  if (graph.has_link_times()) {
    std::vector<double> times;
    for (const Link& link : graph.links()) {
      times.push_back(link.time.value_or(std::numeric_limits<double>::quiet_NaN()));
    }
    map.write("link_time", times);
  }
  if (graph.has_link_kinds()) {
    std::vector<std::uint8_t> kinds;
    for (const Link& link : graph.links()) {
      kinds.push_back(static_cast<std::uint8_t>(link.kind));
    }
    map.write("link_kind", kinds);
  }
  if (graph.has_floors()) {
    std::vector<std::int32_t> floors;
    for (const Vertex& vertex : graph.vertices()) {
      floors.push_back(vertex.floor.value_or(0));
    }
    map.write("floor", floors);
  }
  std::vector<std::string> names, scenes;
  for (const SegmentSpec& segment : scenario.segments) {
    names.push_back(segment.name);
    scenes.push_back(fmt::format("{}", fmt::join(segment.scenes, ",")));
  }
  map.write_strings("segment_names", names);
  map.write_strings("segment_scenes", scenes);
}

namespace {

// Rows [begin, begin + count) of a block, as a block.
RunBlock rows_of(const RunBlock& block, std::uint64_t begin, std::uint64_t count) {
  const std::size_t width = block.runs > 0 ? block.metrics.size() / block.runs : 0;
  return RunBlock{block.first_run + begin,
                  count,
                  block.cells,
                  block.records.subspan(begin * block.cells, count * block.cells),
                  block.starts.subspan(begin, count),
                  block.totals,
                  block.metrics.subspan(begin * width, count * width)};
}

void append_to(OwnedRunBlock& waiting, const RunBlock& rows) {
  if (waiting.runs == 0) {
    waiting.first_run = rows.first_run;
  }
  waiting.runs += rows.runs;
  waiting.records.insert(waiting.records.end(), rows.records.begin(), rows.records.end());
  waiting.starts.insert(waiting.starts.end(), rows.starts.begin(), rows.starts.end());
  waiting.metrics.insert(waiting.metrics.end(), rows.metrics.begin(), rows.metrics.end());
}

void clear(OwnedRunBlock& waiting) {
  waiting.runs = 0;
  waiting.records.clear();
  waiting.starts.clear();
  waiting.metrics.clear();
}

} // namespace

void ResultsWriter::write_block(const RunBlock& block) {
  if (block.first_run != runs_received_) {
    throw std::logic_error("ResultsWriter: blocks out of order");
  }
  require_finite_block(experiment_, block, output_.destination().string());
  runs_received_ += block.runs;
  if (experiment_.scenario().records == RecordsMode::none) {
    return;
  }
  // Whole chunks only: first the chunk that the waiting rows began, then the block's own whole
  // chunks straight from its storage, and what is left waits for the next block.
  std::uint64_t used = 0;
  if (waiting_.runs > 0) {
    used = std::min(block.runs, chunk_rows_ - waiting_.runs);
    append_to(waiting_, rows_of(block, 0, used));
    if (waiting_.runs < chunk_rows_) {
      return;
    }
    append_runs(waiting_.view());
    clear(waiting_);
  }
  for (; block.runs - used >= chunk_rows_; used += chunk_rows_) {
    append_runs(rows_of(block, used, chunk_rows_));
  }
  if (used < block.runs) {
    append_to(waiting_, rows_of(block, used, block.runs - used));
  }
}

void ResultsWriter::append_runs(const RunBlock& rows) const {
  const RecordColumns columns = RecordColumns::of(rows.records);
  const h5::Node runs = file_->group("runs");
  runs.append_rows<std::uint32_t>("start", rows.starts);
  runs.append_rows<std::uint8_t>("success", columns.success);
  runs.append_rows<std::uint8_t>("end", columns.end);
  runs.append_rows<std::uint32_t>("steps", columns.steps);
  runs.append_rows<std::uint32_t>("replans", columns.replans);
  runs.append_rows<double>("time", columns.time);
  runs.append_rows<double>("path_length", columns.path_length);
  runs.append_rows<std::uint32_t>("final_vertex", columns.final_vertex);
  append_metric_columns(runs, experiment_, rows);
}

void ResultsWriter::finish(const std::vector<CellSummary>& cells) {
  require_finite_cells(experiment_, cells, output_.destination().string());
  if (waiting_.runs > 0) {
    append_runs(waiting_.view());
    clear(waiting_);
  }
  const h5::Node group = file_->create_group("cells");
  std::vector<std::string> planner, planner_name, modality;
  std::vector<std::int32_t> tau;
  std::vector<std::int64_t> baseline;
  std::vector<CellTotals> totals;
  std::vector<double> rate, ci_low, ci_high, mean_steps, mean_time, mean_length, difference, difference_low,
      difference_high, mcnemar_p;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const CellSummary& cell = cells[c];
    const CellTotals& total = cell.totals;
    const double n = static_cast<double>(std::max<std::uint64_t>(total.runs, 1));
    planner.push_back(cell.planner);
    planner_name.push_back(experiment_.scenario().planners[experiment_.cells()[c].planner].name);
    modality.push_back(cell.modality);
    tau.push_back(cell.tau);
    totals.push_back(total);
    rate.push_back(cell.rate);
    ci_low.push_back(cell.interval.low);
    ci_high.push_back(cell.interval.high);
    mean_steps.push_back(static_cast<double>(total.steps) / n);
    mean_time.push_back(total.time.value() / n);
    mean_length.push_back(total.path_length.value() / n);
    baseline.push_back(cell.baseline ? static_cast<std::int64_t>(*cell.baseline) : -1);
    difference.push_back(cell.versus_baseline.difference);
    difference_low.push_back(cell.baseline ? cell.versus_baseline.difference_interval.low : 0.0);
    difference_high.push_back(cell.baseline ? cell.versus_baseline.difference_interval.high : 0.0);
    mcnemar_p.push_back(cell.versus_baseline.mcnemar_p);
  }
  group.write_strings("planner", planner);
  group.write_strings("planner_name", planner_name);
  group.write_strings("modality", modality);
  group.write("tau", tau);
  write_cell_totals(group, totals, CellTotalsFields::of(experiment_));
  group.write("rate", rate);
  group.write("ci_low", ci_low);
  group.write("ci_high", ci_high);
  group.write("mean_steps", mean_steps);
  group.write("mean_time", mean_time);
  group.write("mean_path_length", mean_length);
  group.write("baseline", baseline);
  group.write("difference", difference);
  group.write("difference_ci_low", difference_low);
  group.write("difference_ci_high", difference_high);
  group.write("mcnemar_p", mcnemar_p);
  file_.reset(); // close before the rename
  reach_fault_point("results-temporary", 0);
  output_.commit();
}

FinishedResults read_finished_results(const fs::path& path) {
  const h5::Node file = h5::open_layout(path, kResultsFiletype, kResultsVersion);
  FinishedResults results;
  results.inputs_key = read_provenance(file).inputs_key;
  const std::int64_t runs = file.int_attribute("runs");
  if (runs < 1) {
    file.fail("runs", "is not a positive number of runs");
  }
  results.runs = static_cast<std::uint64_t>(runs);
  results.records = file.string_attribute("records");
  results.vision_source = file.string_attribute("vision_source");
  const h5::Node cells = file.group("cells");
  results.planner = cells.read_strings("planner");
  const auto count = static_cast<hsize_t>(results.planner.size());
  const auto per_cell = [&](const char* name) {
    std::vector<std::string> column = cells.read_strings(name);
    if (column.size() != count) {
      cells.fail(name, fmt::format("holds {} rows, expected {}", column.size(), count));
    }
    return column;
  };
  results.planner_name = per_cell("planner_name");
  results.modality = per_cell("modality");
  results.tau = cells.read_shaped<std::int32_t>("tau", {count});
  results.baseline = cells.read_shaped<std::int64_t>("baseline", {count});
  for (hsize_t c = 0; c < count; ++c) {
    if (results.baseline[c] < -1 || results.baseline[c] >= static_cast<std::int64_t>(count)) {
      cells.fail("baseline", fmt::format("cell {}: {} is neither −1 nor a cell", c, results.baseline[c]));
    }
  }
  results.totals = read_cell_totals(cells, count);
  return results;
}

std::vector<CellSummary> cell_summaries(const FinishedResults& results) {
  std::vector<CellSummary> cells;
  for (std::size_t c = 0; c < results.planner.size(); ++c) {
    const std::int64_t baseline = results.baseline[c];
    cells.push_back(summarise_cell(results.planner[c], results.modality[c], results.tau[c], results.totals[c],
                                   baseline < 0 ? std::nullopt : std::optional<std::size_t>(baseline)));
  }
  return cells;
}

} // namespace hazsim
