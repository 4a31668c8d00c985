#include "hazsim/study/scenario_generator.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/data/scene_summary.hpp"

#include "generators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace hazsim {

namespace {

// The mean true danger Σ d·p(d) of a scene's test images, for the default intact scene.
std::map<std::string, double> test_scene_mean_danger(const Dataset& dataset) {
  std::map<std::string, double> means;
  for (const SceneSummary& scene : scene_summaries(dataset, Split::test)) {
    means[scene.id] = scene.mean_level;
  }
  return means;
}

} // namespace

ResolvedGenerator resolve_generator(const FamilySpec& family, const Dataset& dataset) {
  const std::map<std::string, double> test_scenes = test_scene_mean_danger(dataset);
  const std::string place = fmt::format("line {} (generator)", family.generator.line);
  const auto require_test_scene = [&](const std::string& scene) {
    if (test_scenes.count(scene) == 0) {
      throw InputError(family.file.string(), place,
                       fmt::format("'{}' is not a scene of the dataset's test split (hazards draw test images only)",
                                   scene));
    }
  };
  ResolvedGenerator resolved{family.generator, family.generator.intact_scene, family.generator.hazard_scenes};
  if (resolved.intact_scene.empty()) {
    resolved.intact_scene =
        std::min_element(test_scenes.begin(), test_scenes.end(), [](const auto& a, const auto& b) {
          return a.second < b.second;
        })->first;
  }
  require_test_scene(resolved.intact_scene);
  if (resolved.hazard_scenes.empty()) {
    for (const auto& [scene, mean] : test_scenes) {
      if (scene != resolved.intact_scene) {
        resolved.hazard_scenes.push_back(scene);
      }
    }
  }
  for (const std::string& scene : resolved.hazard_scenes) {
    require_test_scene(scene);
    if (scene == resolved.intact_scene) {
      throw InputError(family.file.string(), place, "the intact scene '" + scene + "' is also a hazard scene");
    }
  }
  if (resolved.hazard_scenes.empty()) {
    throw InputError(family.file.string(), place, "no hazard scene to draw from");
  }
  return resolved;
}

GeneratedHazards generate_hazards(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index,
                                  const std::string& family_file) {
  switch (generator.spec.kind) {
  case GeneratorKind::random_segments: return generators::random_segments(generator, base, index);
  case GeneratorKind::random_blobs: return generators::random_blobs(generator, base, index);
  case GeneratorKind::decision_point: return generators::decision_point(generator, base, index, family_file);
  case GeneratorKind::fire_spread: return generators::fire_spread(generator, base, index, family_file);
  }
  throw std::logic_error("generate_hazards: unknown generator");
}

namespace generators {

GeneratedSegment intact_rest(const ResolvedGenerator& generator) {
  return GeneratedSegment{"intact", {}, true, {generator.intact_scene}};
}

} // namespace generators
} // namespace hazsim
