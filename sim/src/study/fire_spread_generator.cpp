// fire-spread: the base's own scenes, and a fire spreading between compartments (ignition-spread,
// exponential delays) from random ignitions at a random rate.

#include "generators.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/study/generated_scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace hazsim::generators {

GeneratedHazards fire_spread(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index,
                             const std::string& family_file) {
  const GeneratorSpec& spec = generator.spec;
  const Graph& graph = base.graph;
  // A fire that starts at an exit or where the team stands says little about escaping it.
  std::vector<VertexIndex> candidates;
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    if (!graph.is_exit(v) && std::find(base.starts.begin(), base.starts.end(), v) == base.starts.end()) {
      candidates.push_back(v);
    }
  }
  if (candidates.size() < spec.ignitions) {
    throw InputError(family_file, fmt::format("line {} (generator.ignitions)", spec.line),
                     fmt::format("{} ignitions asked for, but only {} vertices are neither an exit nor a start",
                                 spec.ignitions, candidates.size()));
  }
  RandomStream ignition_stream = generator_stream(generator, index, 0);
  const std::vector<std::uint32_t> drawn =
      sample_without_replacement(ignition_stream, static_cast<std::uint32_t>(candidates.size()), spec.ignitions);
  // Log-uniform: as likely to be twice as fast as twice as slow.
  const double rate = spec.rate_low * std::pow(spec.rate_high / spec.rate_low, generator_stream(generator, index, 1).uniform());
  GeneratedHazards hazards;
  for (const SegmentSpec& segment : base.segments) {
    hazards.segments.push_back(GeneratedSegment{segment.name, segment.vertices, false, segment.scenes});
  }
  toml::table hazard;
  hazard.insert("model", "ignition-spread");
  toml::array ids;
  std::vector<std::string> named;
  for (const std::uint32_t i : drawn) {
    push_vertex_id(ids, graph.vertex(candidates[i]));
    named.push_back(graph.vertex(candidates[i]).id);
  }
  hazard.insert("ignitions", std::move(ids));
  hazard.insert("delay", "exponential");
  hazard.insert("rate", rate);
  hazard.insert("known", spec.known);
  hazards.hazard = std::move(hazard);
  hazards.summary = fmt::format("fire from {} at rate {:.4g} /s ({:.0f} s per link on average)", fmt::join(named, ", "),
                                rate, 1 / rate);
  return hazards;
}

} // namespace hazsim::generators
