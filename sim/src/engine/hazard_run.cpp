#include "hazsim/engine/hazard_run.hpp"

#include "hazsim/engine/world.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <stdexcept>

namespace hazsim {

namespace {

void simulate_linear_spread(const Experiment& experiment, const HazardSpec& hazard, std::span<const int> start_levels,
                            double until, std::uint64_t max_steps, HazardRun& result) {
  const Scenario& scenario = experiment.scenario();
  LinearSpread spread(result.adjacency, draw_linear_spread(hazard, result.adjacency, scenario.segment_of_vertex,
                                                           start_levels, scenario.seed, result.run));
  result.changes.resize(start_levels.size());
  for (VertexIndex v = 0; v < start_levels.size(); ++v) {
    result.changes[v].emplace_back(0.0, spread.level(v));
  }
  result.z.emplace_back(spread.z().begin(), spread.z().end());
  while (spread.step() < max_steps && static_cast<double>(spread.step() + 1) * hazard.step <= until &&
         !spread.settled()) {
    spread.advance();
    const double time = static_cast<double>(spread.step()) * hazard.step;
    result.z.emplace_back(spread.z().begin(), spread.z().end());
    for (const VertexIndex v : spread.changed()) {
      result.changes[v].emplace_back(time, spread.level(v));
    }
  }
  result.draws = spread.draws();
}

void simulate_ignition_spread(const Experiment& experiment, const HazardSpec& hazard, std::span<const int> start_levels,
                              double until, HazardRun& result) {
  result.ignition = draw_run_ignition_spread(experiment.scenario(), hazard, result.adjacency, result.run);
  std::vector<int> levels(start_levels.begin(), start_levels.end());
  const std::vector<LevelChange> changes = ignition_spread_changes(hazard.ignition, result.ignition, levels, until);
  result.changes.resize(levels.size());
  for (VertexIndex v = 0; v < levels.size(); ++v) {
    result.changes[v].emplace_back(0.0, levels[v]);
  }
  for (const LevelChange& change : changes) {
    result.changes[change.vertex].emplace_back(change.time, change.level);
  }
}

} // namespace

HazardRun simulate_hazard_run(const Experiment& experiment, const HazardSpec& hazard, std::uint64_t run, double until,
                              std::uint64_t max_steps) {
  if (hazard.is_static()) {
    throw std::invalid_argument("simulate_hazard_run: the static hazard does not evolve");
  }
  const Scenario& scenario = experiment.scenario();
  World world;
  sample_world(experiment, run, world);
  std::vector<int> start_levels(scenario.graph.vertex_count());
  for (VertexIndex v = 0; v < start_levels.size(); ++v) {
    start_levels[v] = experiment.observations().image(world.image(v)).mode;
  }
  HazardRun result;
  result.run = run;
  result.adjacency = UndirectedAdjacency(scenario.graph);
  if (hazard.model == HazardModel::ignition_spread) {
    simulate_ignition_spread(experiment, hazard, start_levels, until, result);
  } else {
    simulate_linear_spread(experiment, hazard, start_levels, until, max_steps, result);
  }
  return result;
}

std::string hazard_run_json(const Experiment& experiment, const HazardSpec& hazard, const HazardRun& run) {
  using json = nlohmann::ordered_json;
  const Graph& graph = experiment.scenario().graph;
  const bool ignition = hazard.model == HazardModel::ignition_spread;
  json document{{"model", kHazardModelWords.name(hazard.model)}};
  if (!ignition) {
    document["step"] = hazard.step;
  }
  document["run"] = run.run;
  json vertices = json::array();
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    json changes = json::array();
    for (const auto& [time, level] : run.changes[v]) {
      changes.push_back({time, level});
    }
    json vertex{{"id", graph.vertex(v).id}};
    if (ignition) {
      const double at = run.ignition.ignition[v];
      vertex["ignition"] = at == kNeverIgnites ? json(nullptr) : json(at);
    } else {
      vertex["growth"] = run.draws.growth[v];
      vertex["initial"] = run.draws.initial[v];
    }
    vertex["changes"] = changes;
    vertices.push_back(std::move(vertex));
  }
  json links = json::array();
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    for (std::uint32_t slot = run.adjacency.first(v); slot < run.adjacency.first(v + 1); ++slot) {
      const VertexIndex u = run.adjacency.neighbour(slot);
      if (ignition) { // one entry per direction
        links.push_back({{"source", graph.vertex(v).id}, {"target", graph.vertex(u).id}, {"delay", run.ignition.delay[slot]}});
      } else if (u > v) {
        links.push_back({{"source", graph.vertex(v).id}, {"target", graph.vertex(u).id}, {"spread", run.draws.spread[slot]}});
      }
    }
  }
  document["vertices"] = vertices;
  document["links"] = links;
  if (ignition) {
    return document.dump();
  }
  json steps = json::array();
  for (std::size_t t = 0; t < run.z.size(); ++t) {
    steps.push_back({{"time", static_cast<double>(t) * hazard.step}, {"z", run.z[t]}});
  }
  document["steps"] = steps;
  return document.dump();
}

std::string hazard_run_text(const Experiment& experiment, const HazardSpec& hazard, const HazardRun& run) {
  const Graph& graph = experiment.scenario().graph;
  if (hazard.model == HazardModel::ignition_spread) {
    std::string text = fmt::format("hazard: {}; run {}\n", hazard_description(hazard), run.run);
    text += fmt::format("{:<12} {:>10}  level changes [time s, level]\n", "vertex", "ignition s");
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      std::string changes;
      for (const auto& [time, level] : run.changes[v]) {
        changes += fmt::format(" [{:g}, {}]", time, level);
      }
      const double at = run.ignition.ignition[v];
      text += fmt::format("{:<12} {:>10} {}\n", graph.vertex(v).id, at == kNeverIgnites ? "never" : fmt::format("{:.2f}", at),
                          changes);
    }
    return text;
  }
  std::string text = fmt::format("hazard: {}, a step every {:g} s; run {}, {} steps computed\n",
                                 kHazardModelWords.name(hazard.model), hazard.step, run.run, run.z.size() - 1);
  text += fmt::format("{:<12} {:>8} {:>8}  level changes [time s, level]\n", "vertex", "ξ", "z(0)");
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    std::string changes;
    for (const auto& [time, level] : run.changes[v]) {
      changes += fmt::format(" [{:g}, {}]", time, level);
    }
    text += fmt::format("{:<12} {:>8.4f} {:>8g} {}\n", graph.vertex(v).id, run.draws.growth[v], run.draws.initial[v], changes);
  }
  return text;
}

} // namespace hazsim
