#include "hazsim/engine/hazard_timeline.hpp"

#include "hazsim/core/rng.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/hazard/linear_spread.hpp"
#include "hazsim/scenario/experiment.hpp"

namespace hazsim {
namespace {

// The image vertex v shows after its version-th change, at `level`.
std::uint32_t draw_image(const Experiment& experiment, std::uint64_t run, VertexIndex v, std::uint32_t version,
                         int level) {
  const auto pool = experiment.level_pool(experiment.scenario().segment_of_vertex[v], level);
  if (pool.size() == 1) {
    return pool.front();
  }
  return pool[RandomStream(experiment.scenario().seed, RandomPurpose::hazard_image, run, v, version).below(pool.size())];
}

} // namespace

std::span<const HazardChange> HazardTimeline::group(std::size_t k) const {
  const std::size_t end = k + 1 < group_begin.size() ? group_begin[k + 1] : changes.size();
  return std::span<const HazardChange>(changes).subspan(group_begin[k], end - group_begin[k]);
}

void sample_hazard(const Experiment& experiment, World& world) {
  world.hazard.clear();
  const Scenario& scenario = experiment.scenario();
  if (scenario.hazard.is_static()) {
    return;
  }
  const ObservationModel& model = experiment.observations();
  const std::size_t n = experiment.graph().vertex_count();
  std::vector<int> start_levels(n);
  for (VertexIndex v = 0; v < n; ++v) {
    start_levels[v] = model.image(world.image[v]).mode;
  }
  LinearSpread spread(experiment.hazard_adjacency(),
                      draw_linear_spread(scenario.hazard, experiment.hazard_adjacency(), scenario.segment_of_vertex,
                                         start_levels, scenario.seed, world.run));
  for (VertexIndex v = 0; v < n; ++v) {
    if (spread.level(v) != start_levels[v]) { // a segment's `initial` the drawn image does not show
      world.image[v] = draw_image(experiment, world.run, v, 0, spread.level(v));
    }
  }
  std::vector<std::uint32_t> versions(n, 0);
  const double step = scenario.hazard.step;
  while (!spread.settled() && static_cast<double>(spread.step() + 1) * step <= experiment.hazard_horizon()) {
    spread.advance();
    if (spread.changed().empty()) {
      continue;
    }
    const double time = static_cast<double>(spread.step()) * step;
    world.hazard.group_begin.push_back(static_cast<std::uint32_t>(world.hazard.changes.size()));
    for (const VertexIndex v : spread.changed()) {
      const std::uint32_t version = ++versions[v];
      world.hazard.changes.push_back(
          HazardChange{time, v, spread.level(v), draw_image(experiment, world.run, v, version, spread.level(v)), version});
    }
  }
}

} // namespace hazsim
