// `hazsim run SCENARIO --planner P --modality M --tau T --run R`: replays one mission of a sweep.

#include "commands.hpp"
#include "experiment_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/file_io.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>

namespace hazsim::cli {
namespace {

struct RunOptions {
  ExperimentOptions experiment;
  std::string planner;
  std::string modality;
  int tau = 0;
  std::uint64_t run = 0;
  bool trace = false;
  std::string json;
};

std::size_t find_cell(const Experiment& experiment, const RunOptions& options) {
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const Cell& cell = experiment.cells()[c];
    if (experiment.scenario().planners[cell.planner].label == options.planner &&
        cell.modality.name() == options.modality && cell.tau == options.tau) {
      return c;
    }
  }
  std::string cells;
  for (std::size_t c = 0; c < experiment.cells().size() && c < 8; ++c) {
    cells += (cells.empty() ? "" : ", ") + experiment.cell_name(c);
  }
  throw UsageError(fmt::format("the scenario has no cell {}/{}/τ={} (cells are planner label/modality/τ, e.g. {}{})",
                               options.planner, options.modality, options.tau, cells,
                               experiment.cells().size() > 8 ? ", …" : ""));
}

// Everything analysis/plot_map.py draws: the map, this run's world and the mission's path.
nlohmann::ordered_json trace_json(const Experiment& experiment, std::size_t cell, std::uint64_t run,
                                  const MissionRecord& record, const std::vector<TraceEntry>& trace) {
  using json = nlohmann::ordered_json;
  const Graph& graph = experiment.graph();
  const Cell& c = experiment.cells()[cell];
  World world;
  sample_world(experiment, run, world);
  json document;
  document["scenario"] = experiment.scenario().name;
  document["planner"] = experiment.scenario().planners[c.planner].label;
  document["modality"] = c.modality.name();
  document["tau"] = c.tau;
  document["run"] = run;
  document["vision_source"] = experiment.inputs().vision ? experiment.inputs().vision->source : "none";
  document["record"] = {{"end", mission_end_name(record.end)}, {"success", record.success()},
                        {"steps", record.steps}, {"time", record.time}, {"path_length", record.path_length},
                        {"final_vertex", graph.vertex(record.final_vertex).id}};
  json vertices = json::array();
  const auto& dataset = *experiment.inputs().dataset;
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    const Vertex& vertex = graph.vertex(v);
    const PoolImage& image = experiment.observations().image(world.image[v]);
    const Image& source = dataset.images()[image.dataset_index];
    json entry = {{"id", vertex.id}, {"exit", vertex.exit},
                  {"segment", experiment.scenario().segments[experiment.scenario().segment_of_vertex[v]].name},
                  {"image", source.img_path}, {"scene", source.movie + "/" + source.scene},
                  {"truth", image.truth}, {"mode", image.mode},
                  {"survival", survival_probability(image.truth, c.tau)}};
    if (vertex.has_position) {
      entry["x"] = vertex.x;
      entry["y"] = vertex.y;
    }
    vertices.push_back(std::move(entry));
  }
  json links = json::array();
  for (const Link& link : graph.links()) {
    links.push_back({graph.vertex(link.source).id, graph.vertex(link.target).id});
  }
  json path = json::array({graph.vertex(world.start).id});
  json events = json::array();
  for (const TraceEntry& entry : trace) {
    if (entry.event.kind == EventKind::arrive) {
      path.push_back(graph.vertex(entry.event.vertex).id);
    }
    events.push_back({{"time", entry.event.time}, {"sequence", entry.event.sequence},
                      {"event", event_name(entry.event.kind)}, {"vertex", graph.vertex(entry.event.vertex).id},
                      {"detail", entry.detail}});
  }
  document["start"] = graph.vertex(world.start).id;
  document["vertices"] = vertices;
  document["links"] = links;
  document["path"] = path;
  document["events"] = events;
  return document;
}

void run(const RunOptions& options) {
  const auto session = open_session(options.experiment);
  const Experiment& experiment = session->experiment();
  if (options.run >= experiment.scenario().runs) {
    throw UsageError(fmt::format("--run {} is outside the scenario's runs 0..{}", options.run,
                                 experiment.scenario().runs - 1));
  }
  const std::size_t cell = find_cell(experiment, options);
  std::vector<TraceEntry> trace;
  const bool want_trace = options.trace || !options.json.empty();
  const MissionRecord record =
      replay_mission(experiment, session->registry, cell, options.run, want_trace ? &trace : nullptr);
  if (options.trace) {
    fmt::print("{}", format_trace(experiment, trace));
  }
  fmt::print("{} run {}: {} at vertex {} after {} steps, {:.3f} s, {:.2f} m ({} replans)\n",
             experiment.cell_name(cell), options.run, mission_end_name(record.end),
             experiment.graph().vertex(record.final_vertex).id, record.steps, record.time, record.path_length,
             record.replans);
  if (const std::string note = vision_source_note(experiment); !note.empty() && experiment.cells()[cell].modality.uses_vision()) {
    fmt::print("{}\n", note);
  }
  if (!options.json.empty()) {
    write_file_atomically(options.json, trace_json(experiment, cell, options.run, record, trace).dump(1) + "\n");
    fmt::print("trace: {}\n", options.json);
  }
}

} // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  auto* command = app.add_subcommand("run", "Replay one mission of a scenario's sweep (the same simulation), "
                                            "optionally with its event trace");
  add_experiment_options(*command, options->experiment);
  command->add_option("--planner", options->planner, "planner label")->required();
  command->add_option("--modality", options->modality, "modality, e.g. VL-10")->required();
  command->add_option("--tau", options->tau, "tolerated danger τ")->required()->check(CLI::Range(1, 5));
  command->add_option("--run", options->run, "run index (0-based)")->required();
  command->add_flag("--trace", options->trace, "print the mission's event trace");
  command->add_option("--json", options->json, "write the map, the run's world, the path and the events as JSON");
  command->callback([options] { run(*options); });
}

} // namespace hazsim::cli
