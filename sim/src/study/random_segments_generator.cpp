// random-segments: the base scenario's segments, each intact or damaged by one test scene.

#include "generators.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim::generators {

GeneratedHazards random_segments(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index) {
  const GeneratorSpec& spec = generator.spec;
  GeneratedHazards hazards;
  std::vector<std::string> damaged;
  for (std::uint32_t s = 0; s < base.segments.size(); ++s) {
    RandomStream stream = generator_stream(generator, index, s);
    GeneratedSegment segment{base.segments[s].name, base.segments[s].vertices, false, {}};
    if (stream.uniform() < spec.intact_probability) {
      segment.scenes = {generator.intact_scene};
    } else {
      const std::string& scene = generator.hazard_scenes[stream.below(generator.hazard_scenes.size())];
      segment.scenes = {scene};
      if (stream.uniform() < spec.mixed_probability) {
        segment.scenes.push_back(generator.intact_scene);
      }
      damaged.push_back(fmt::format("{}: {}{}", segment.name, scene, segment.scenes.size() > 1 ? " (in places)" : ""));
    }
    hazards.segments.push_back(std::move(segment));
  }
  hazards.summary = damaged.empty() ? "every segment intact" : fmt::format("{}", fmt::join(damaged, "; "));
  return hazards;
}

} // namespace hazsim::generators
