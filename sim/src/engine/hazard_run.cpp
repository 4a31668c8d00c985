#include "hazsim/engine/hazard_run.hpp"

#include "hazsim/engine/world.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <stdexcept>

namespace hazsim {

HazardRun simulate_hazard_run(const Experiment& experiment, const HazardSpec& hazard, std::uint64_t run, double until,
                              std::uint64_t max_steps) {
  if (hazard.model != HazardModel::linear_spread) {
    throw std::invalid_argument("simulate_hazard_run: only the linear-spread model evolves");
  }
  const Scenario& scenario = experiment.scenario();
  World world;
  sample_world(experiment, run, world);
  std::vector<int> start_levels(scenario.graph.vertex_count());
  for (VertexIndex v = 0; v < start_levels.size(); ++v) {
    start_levels[v] = experiment.observations().image(world.image[v]).mode;
  }
  HazardRun result;
  result.run = run;
  result.adjacency = UndirectedAdjacency(scenario.graph);
  LinearSpread spread(result.adjacency,
                      draw_linear_spread(hazard, result.adjacency, scenario.segment_of_vertex, start_levels,
                                         scenario.seed, run));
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
  return result;
}

std::string hazard_run_json(const Experiment& experiment, const HazardSpec& hazard, const HazardRun& run) {
  using json = nlohmann::ordered_json;
  const Graph& graph = experiment.scenario().graph;
  json document{{"model", kHazardModelWords.name(hazard.model)}, {"step", hazard.step}, {"run", run.run}};
  json vertices = json::array();
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    json changes = json::array();
    for (const auto& [time, level] : run.changes[v]) {
      changes.push_back({time, level});
    }
    vertices.push_back({{"id", graph.vertex(v).id}, {"growth", run.draws.growth[v]}, {"initial", run.draws.initial[v]},
                        {"changes", changes}});
  }
  json links = json::array();
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    for (std::uint32_t slot = run.adjacency.first(v); slot < run.adjacency.first(v + 1); ++slot) {
      if (run.adjacency.neighbour(slot) > v) {
        links.push_back({{"source", graph.vertex(v).id}, {"target", graph.vertex(run.adjacency.neighbour(slot)).id},
                         {"spread", run.draws.spread[slot]}});
      }
    }
  }
  json steps = json::array();
  for (std::size_t t = 0; t < run.z.size(); ++t) {
    steps.push_back({{"time", static_cast<double>(t) * hazard.step}, {"z", run.z[t]}});
  }
  document["vertices"] = vertices;
  document["links"] = links;
  document["steps"] = steps;
  return document.dump();
}

std::string hazard_run_text(const Experiment& experiment, const HazardSpec& hazard, const HazardRun& run) {
  const Graph& graph = experiment.scenario().graph;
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
