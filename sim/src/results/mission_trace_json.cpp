#include "hazsim/results/mission_trace_json.hpp"

#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace hazsim {

std::string mission_trace_json(const Experiment& experiment, std::size_t cell, std::uint64_t run,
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
  const PlannerSpec& spec = experiment.scenario().planners[c.planner];
  document["planner_name"] = spec.name;
  json parameters = json::object();
  for (const auto& entry : spec.parameters.values()) {
    std::visit([&](const auto& v) { parameters[entry.first] = v; }, entry.second);
  }
  document["planner_parameters"] = parameters; // every declared one, defaults included
  document["directed"] = graph.directed();
  document["length_unit"] = length_unit(experiment.scenario());
  document["time_unit"] = time_unit(experiment.scenario());
  document["has_coordinates"] = std::any_of(graph.vertices().begin(), graph.vertices().end(),
                                            [](const Vertex& v) { return v.has_position; });
  document["sensing_range"] = experiment.scenario().sensing_range;
  document["prior"] = experiment.scenario().prior.name();
  document["record"] = {{"end", mission_end_name(record.end)}, {"success", record.success()},
                        {"steps", record.steps}, {"replans", record.replans}, {"time", record.time},
                        {"path_length", record.path_length},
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
  json decisions = json::array();
  for (const TraceEntry& entry : trace) {
    if (entry.event.kind == EventKind::arrive) {
      path.push_back(graph.vertex(entry.event.vertex).id);
    }
    events.push_back({{"time", entry.event.time}, {"sequence", entry.event.sequence},
                      {"event", event_name(entry.event.kind)}, {"vertex", graph.vertex(entry.event.vertex).id},
                      {"detail", entry.detail}});
    if (const auto& decision = entry.decision) {
      // nlohmann writes the shortest text that reads back as the same double: ŝ round-trips exactly.
      const json chosen = decision->chosen == kNoVertex ? json(nullptr) : json(graph.vertex(decision->chosen).id);
      json item = {{"step", decision->step}, {"time", entry.event.time},
                     {"vertex", graph.vertex(entry.event.vertex).id}, {"chosen", chosen},
                     {"survival", decision->survival}, {"observed", decision->observed}};
      if (const auto& explanation = decision->explanation) {
        json candidates = json::array();
        for (const DecisionCandidate& candidate : explanation->candidates) {
          candidates.push_back({{"vertex", graph.vertex(candidate.vertex).id}, {"entry_weight", candidate.entry_weight},
                                {"cost_to_exit", candidate.cost_to_exit}, {"arcs", candidate.arcs},
                                {"exit", graph.vertex(candidate.exit).id}});
        }
        item["candidates"] = candidates;
        item["tie"] = explanation->tie;
        item["settled_by"] = explanation->settled_by;
      }
      decisions.push_back(std::move(item));
    }
  }
  document["start"] = graph.vertex(world.start).id;
  document["vertices"] = vertices;
  document["links"] = links;
  document["path"] = path;
  document["events"] = events;
  document["decisions"] = decisions;
  return document.dump(1) + "\n";
}

} // namespace hazsim
