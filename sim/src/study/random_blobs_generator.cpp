// random-blobs: hazard blobs of a radius in arcs around random centres.

#include "generators.hpp"

#include "hazsim/map/hop_distances.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim::generators {

GeneratedHazards random_blobs(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index) {
  const GeneratorSpec& spec = generator.spec;
  const Graph& graph = base.graph;
  const auto n = static_cast<std::uint32_t>(graph.vertex_count());
  RandomStream centres_stream = generator_stream(generator, index, 0);
  const std::vector<std::uint32_t> centres = sample_without_replacement(centres_stream, n, std::min(spec.blobs, n));
  std::vector<bool> taken(n, false);
  GeneratedHazards hazards;
  std::vector<std::string> described;
  for (std::uint32_t b = 0; b < centres.size(); ++b) {
    RandomStream stream = generator_stream(generator, index, 1 + b);
    const std::string& scene = generator.hazard_scenes[stream.below(generator.hazard_scenes.size())];
    const std::vector<std::uint32_t> distance = hop_distances(graph, centres[b], spec.radius, true);
    GeneratedSegment blob{fmt::format("blob {} around {}", b + 1, graph.vertex(centres[b]).id), {}, false, {scene}};
    for (VertexIndex v = 0; v < n; ++v) {
      // One draw per vertex of the ball, in vertex order, whatever earlier blobs took.
      if (distance[v] != kFarAway && stream.uniform() < spec.hazard_probability && !taken[v]) {
        taken[v] = true;
        blob.vertices.push_back(v);
      }
    }
    if (!blob.vertices.empty()) {
      described.push_back(fmt::format("{}: {} ({} vertices)", blob.name, scene, blob.vertices.size()));
      hazards.segments.push_back(std::move(blob));
    }
  }
  hazards.segments.push_back(intact_rest(generator));
  hazards.summary = described.empty() ? "no vertex damaged" : fmt::format("{}", fmt::join(described, "; "));
  return hazards;
}

} // namespace hazsim::generators
