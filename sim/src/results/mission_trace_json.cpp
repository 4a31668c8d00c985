#include "hazsim/results/mission_trace_json.hpp"

#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace hazsim {
namespace {
using json = nlohmann::ordered_json;

// What the mission ran: scenario, cell, planner with every declared parameter, and the map's units.
json mission_header_json(const Experiment& experiment, const Cell& c, std::uint64_t run) {
  const Graph& graph = experiment.graph();
  const PlannerSpec& spec = experiment.scenario().planners[c.planner];
  json document;
  document["scenario"] = experiment.scenario().name;
  document["planner"] = spec.label;
  document["modality"] = c.modality.name();
  document["tau"] = c.tau;
  document["run"] = run;
  document["vision_source"] = experiment.inputs().vision ? experiment.inputs().vision->source : "none";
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
  return document;
}

// Every vertex with its sampled image, true danger and true survival at the cell's τ.
json vertices_json(const Experiment& experiment, const Cell& c, const World& world) {
  const Graph& graph = experiment.graph();
  const auto& dataset = *experiment.inputs().dataset;
  json vertices = json::array();
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    const Vertex& vertex = graph.vertex(v);
    const PoolImage& image = experiment.observations().image(world.image(v));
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
    if (vertex.floor) {
      entry["floor"] = *vertex.floor;
    }
    vertices.push_back(std::move(entry));
  }
  return vertices;
}

// The vertices observed for the first time on one arrival, with what was sensed and the belief it
// left: [{"vertex", "vision" (y_V or null), "words": [{"keyword", "level"}], "belief", "survival"}].
json observations_json(const Experiment& experiment, const std::vector<TraceObservation>* observations) {
  json list = json::array();
  if (!observations) {
    return list;
  }
  const auto& keywords = experiment.inputs().dataset->keywords();
  for (const TraceObservation& observation : *observations) {
    json words = json::array();
    for (const auto& [keyword, level] : observation.sensed.words) {
      words.push_back({{"keyword", keywords[keyword].text}, {"level", level}});
    }
    const json vision = observation.sensed.vision ? json(observation.sensed.vision) : json(nullptr);
    list.push_back({{"vertex", experiment.graph().vertex(observation.vertex).id}, {"vision", vision},
                    {"words", words}, {"belief", observation.belief}, {"survival", observation.survival}});
  }
  return list;
}

// The danger drawn on entering a vertex, or null where nothing was entered (the start).
json danger_json(const Experiment& experiment, const TraceDangerDraw* danger) {
  if (!danger) {
    return nullptr;
  }
  const PoolImage& image = experiment.observations().image(danger->image);
  return {{"level", danger->level}, {"visit", danger->visit}, {"survived", danger->survived},
          {"image", experiment.inputs().dataset->images()[image.dataset_index].img_path}};
}

// The evolving hazard the mission met: the model, and every change until the mission ended (the
// `vertices` give each vertex's image at the start).
json hazard_json(const Experiment& experiment, const World& world, double until) {
  const HazardSpec& hazard = experiment.scenario().hazard;
  const auto& dataset = *experiment.inputs().dataset;
  json changes = json::array();
  for (const HazardChange& change : world.hazard.changes) {
    if (change.time > until) {
      break;
    }
    const PoolImage& image = experiment.observations().image(change.image);
    changes.push_back({{"time", change.time}, {"vertex", experiment.graph().vertex(change.vertex).id},
                       {"level", change.level}, {"image", dataset.images()[image.dataset_index].img_path}});
  }
  json document{{"model", kHazardModelWords.name(hazard.model)}, {"step", hazard.step}, {"changes", changes}};
  if (hazard.known) { // the planners were told the model (docs/semantics.md §3.9)
    document["known"] = true;
  }
  if (hazard.has_closures()) { // what closed up to the end of the mission, whether the team knew or not
    const Graph& graph = experiment.graph();
    json closures = json::array();
    for (const ClosureEvent& event : world.hazard.closures) {
      if (event.time > until) {
        break;
      }
      const ClosureSpec& closure = hazard.closures[event.closure];
      json item{{"time", event.time}, {"target", kClosureTargetWords.name(closure.target)}};
      if (closure.target == ClosureTarget::link) {
        item["link"] = {graph.vertex(closure.vertex).id, graph.vertex(closure.other).id};
      } else {
        item["vertex"] = graph.vertex(closure.vertex).id;
      }
      item["told"] = closure.told;
      closures.push_back(item);
    }
    document["closures"] = closures;
  }
  return document;
}

json arc_json(const Graph& graph, const std::optional<ArcIndex>& arc) {
  if (!arc) {
    return nullptr;
  }
  const Arc& walked = graph.arc(*arc);
  return {{"source", graph.vertex(walked.source).id}, {"target", graph.vertex(walked.target).id},
          {"length", walked.length}};
}

// One decision with what the planner weighed. nlohmann writes the shortest text that reads back as
// the same double, so ŝ and the costs round-trip exactly.
json decision_json(const Graph& graph, const TraceEntry& entry, const TraceDecision& decision) {
  const json chosen = decision.chosen == kNoVertex ? json(nullptr) : json(graph.vertex(decision.chosen).id);
  json item = {{"step", decision.step}, {"time", entry.event.time},
               {"vertex", graph.vertex(entry.event.vertex).id}, {"chosen", chosen},
               {"survival", decision.survival}, {"observed", decision.observed},
               {"beliefs", decision.beliefs}, {"arc", arc_json(graph, decision.arc)}};
  if (const auto& explanation = decision.explanation) {
    json candidates = json::array();
    for (const DecisionCandidate& candidate : explanation->candidates) {
      if (candidate.value) { // an exact planner's value: no path behind it
        candidates.push_back({{"vertex", graph.vertex(candidate.vertex).id},
                              {"entry_weight", candidate.entry_weight},
                              {"cost_to_exit", candidate.cost_to_exit},
                              {"value", *candidate.value}});
        continue;
      }
      candidates.push_back({{"vertex", graph.vertex(candidate.vertex).id}, {"entry_weight", candidate.entry_weight},
                            {"cost_to_exit", candidate.cost_to_exit}, {"arcs", candidate.arcs},
                            {"exit", candidate.exit == kNoVertex ? json(nullptr) : json(graph.vertex(candidate.exit).id)}});
    }
    item["candidates"] = candidates;
    item["tie"] = explanation->tie;
    item["settled_by"] = explanation->settled_by;
  }
  return item;
}
} // namespace

std::string mission_trace_json(const Experiment& experiment, std::size_t cell, std::uint64_t run,
                               const MissionRecord& record, const std::vector<TraceEntry>& trace) {
  const Graph& graph = experiment.graph();
  const Cell& c = experiment.cells()[cell];
  World world;
  sample_world(experiment, run, world);
  json document = mission_header_json(experiment, c, run);
  document["record"] = {{"end", mission_end_name(record.end)}, {"success", record.success()},
                        {"steps", record.steps}, {"replans", record.replans}, {"time", record.time},
                        {"path_length", record.path_length},
                        {"final_vertex", graph.vertex(record.final_vertex).id}};
  json links = json::array();
  for (const Link& link : graph.links()) {
    // With its length, so that a decision on lengths (shortest-path's metric "length") can be
    // re-derived from the trace alone.
    links.push_back({graph.vertex(link.source).id, graph.vertex(link.target).id, graph.link_length(link)});
  }
  json path = json::array({graph.vertex(world.start).id});
  json events = json::array();
  json decisions = json::array();
  // What the team met since the last decision (the entry into its vertex, then its observation):
  // each decision carries them, and what follows the last one is `last_entry`.
  const TraceEntry* since = nullptr; // the first event after the last decision that met something
  const TraceDangerDraw* drawn = nullptr;
  const std::vector<TraceObservation>* observed = nullptr;
  std::uint32_t steps = 0;
  for (const TraceEntry& entry : trace) {
    if (entry.event.kind == EventKind::arrive) {
      path.push_back(graph.vertex(entry.event.vertex).id);
    }
    steps += entry.event.kind == EventKind::depart ? 1u : 0u;
    const json vertex = entry.event.vertex == kNoVertex ? json(nullptr) : json(graph.vertex(entry.event.vertex).id);
    events.push_back({{"time", entry.event.time}, {"sequence", entry.event.sequence},
                      {"event", event_name(entry.event.kind)}, {"vertex", vertex}, {"detail", entry.detail}});
    if (entry.danger || entry.event.kind == EventKind::observe) {
      since = since ? since : &entry;
      drawn = entry.danger ? &*entry.danger : drawn;
      observed = entry.event.kind == EventKind::observe ? &entry.observations : observed;
    }
    if (entry.decision) {
      json item = decision_json(graph, entry, *entry.decision);
      item["observations"] = observations_json(experiment, observed);
      item["danger"] = danger_json(experiment, drawn);
      decisions.push_back(std::move(item));
      since = nullptr;
      drawn = nullptr;
      observed = nullptr;
    }
  }
  json last_entry = nullptr; // the mission ended where the last decision was taken (or never moved)
  if (since) {
    last_entry = {{"step", steps}, {"time", since->event.time}, {"vertex", graph.vertex(since->event.vertex).id},
                  {"danger", danger_json(experiment, drawn)}, {"observations", observations_json(experiment, observed)}};
  }
  document["start"] = graph.vertex(world.start).id;
  document["vertices"] = vertices_json(experiment, c, world);
  document["links"] = links;
  if (graph.has_link_kinds()) { // per link "walk", "stairs" or "elevator", for the plots
    json kinds = json::array();
    for (const Link& link : graph.links()) {
      kinds.push_back(link_kind_name(link.kind));
    }
    document["link_kinds"] = kinds;
  }
  document["path"] = path;
  document["events"] = events;
  document["decisions"] = decisions;
  document["last_entry"] = last_entry;
  if (!experiment.scenario().hazard.is_frozen()) {
    document["hazard"] = hazard_json(experiment, world, record.time);
  }
  return document.dump(1) + "\n";
}

} // namespace hazsim
