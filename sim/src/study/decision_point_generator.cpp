// decision-point: a hazard on the baseline's route, with an intact way round it.

#include "generators.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/map/hop_distances.hpp"
#include "hazsim/map/path_search.hpp"

#include <fmt/format.h>

namespace hazsim::generators {
namespace {

// The shortest-path planner's route from `start` (fewest arcs, its tie-break), start excluded.
std::vector<VertexIndex> baseline_route(const Graph& graph, VertexIndex start) {
  const std::vector<double> hop(graph.arc_count(), 1.0);
  TargetSearch search;
  search.run_arc_costs(graph, hop, graph.exits());
  std::vector<VertexIndex> route;
  for (VertexIndex v = start; !graph.is_exit(v);) {
    v = search.best_successor_arc_costs(graph, hop, v);
    if (v == kNoVertex) {
      break;
    }
    route.push_back(v);
  }
  return route;
}

} // namespace

GeneratedHazards decision_point(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index,
                                const std::string& family_file) {
  const Graph& graph = base.graph;
  RandomStream stream = generator_stream(generator, index, 0);
  const VertexIndex start = base.starts[stream.below(base.starts.size())];
  std::vector<VertexIndex> candidates = baseline_route(graph, start);
  // Candidates in a random order; the first with an intact way round it is the decision point.
  for (std::size_t k = candidates.size(); k > 1; --k) {
    std::swap(candidates[k - 1], candidates[stream.below(k)]);
  }
  for (VertexIndex centre : candidates) {
    const std::vector<std::uint32_t> distance = hop_distances(graph, centre, generator.spec.radius, true);
    std::vector<bool> blocked(graph.vertex_count(), false);
    GeneratedSegment hazard{fmt::format("hazard around {}", graph.vertex(centre).id), {}, false, {}};
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      if (distance[v] != kFarAway && v != start) {
        blocked[v] = true;
        hazard.vertices.push_back(v);
      }
    }
    if (!exit_reachable_avoiding(graph, start, blocked)) {
      continue;
    }
    hazard.scenes = {generator.hazard_scenes[stream.below(generator.hazard_scenes.size())]};
    GeneratedHazards hazards;
    hazards.start = start;
    hazards.summary = fmt::format("start {}; {} on the baseline's route: {} ({} vertices)", graph.vertex(start).id,
                                  hazard.name, hazard.scenes.front(), hazard.vertices.size());
    hazards.segments.push_back(std::move(hazard));
    hazards.segments.push_back(intact_rest(generator));
    return hazards;
  }
  throw InputError(family_file, fmt::format("line {} (generator)", generator.spec.line),
                   fmt::format("scenario {}: no vertex on the baseline's route from start '{}' leaves an exit "
                               "reachable around a hazard of radius {} (lower `radius`)",
                               index, graph.vertex(start).id, generator.spec.radius));
}

} // namespace hazsim::generators
