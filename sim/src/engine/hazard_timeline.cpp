#include "hazsim/engine/hazard_timeline.hpp"

#include "hazsim/core/rng.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/hazard/ignition_spread.hpp"
#include "hazsim/hazard/linear_spread.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <algorithm>
#include <limits>

namespace hazsim {
namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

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

namespace {

// linear-spread: the changes step by step up to the horizon, or until the hazard settles. A
// segment's `initial` level its vertex's image does not show is the vertex's level at time 0.
std::vector<LevelChange> linear_spread_changes(const Experiment& experiment, std::uint64_t run, std::vector<int>& levels) {
  const Scenario& scenario = experiment.scenario();
  LinearSpread spread(experiment.hazard_adjacency(),
                      draw_linear_spread(scenario.hazard, experiment.hazard_adjacency(), scenario.segment_of_vertex,
                                         levels, scenario.seed, run));
  for (VertexIndex v = 0; v < levels.size(); ++v) {
    levels[v] = spread.level(v);
  }
  std::vector<LevelChange> changes;
  const double step = scenario.hazard.step;
  while (!spread.settled() && static_cast<double>(spread.step() + 1) * step <= experiment.hazard_horizon()) {
    spread.advance();
    for (const VertexIndex v : spread.changed()) {
      changes.push_back(LevelChange{static_cast<double>(spread.step()) * step, v, spread.level(v)});
    }
  }
  return changes;
}

// ignition-spread: the changes of the burning vertices up to the horizon; a vertex burning from
// time 0 starts at its schedule's level.
std::vector<LevelChange> ignition_changes(const Experiment& experiment, std::uint64_t run, std::vector<int>& levels) {
  const Scenario& scenario = experiment.scenario();
  const IgnitionSpreadDraws draws =
      draw_run_ignition_spread(scenario, scenario.hazard, experiment.hazard_adjacency(), run);
  return ignition_spread_changes(scenario.hazard.ignition, draws, levels, experiment.hazard_horizon());
}

} // namespace

IgnitionSpreadDraws draw_run_ignition_spread(const Scenario& scenario, const HazardSpec& hazard,
                                             const UndirectedAdjacency& adjacency, std::uint64_t run) {
  const IgnitionSpreadSpec& ignition = hazard.ignition;
  const std::span<const VertexIndex> pool =
      ignition.ignition_segment ? std::span<const VertexIndex>(scenario.segments[*ignition.ignition_segment].vertices)
                                : std::span<const VertexIndex>();
  return draw_ignition_spread(hazard, scenario.graph, adjacency, scenario.segment_of_vertex, pool, scenario.seed, run);
}

namespace {

// When each closure of the scenario happens in this run: at its time, or at the first moment its
// vertex (a link: either end) is at its threshold level or above — time 0 when it starts there.
// `levels` are the levels at time 0; the timeline's changes follow them.
void time_closures(const HazardSpec& hazard, const std::vector<int>& levels, HazardTimeline& timeline) {
  const auto reaches = [&](VertexIndex v, int threshold) {
    if (levels[v] >= threshold) {
      return 0.0;
    }
    for (const HazardChange& change : timeline.changes) {
      if (change.vertex == v && change.level >= threshold) {
        return change.time;
      }
    }
    return kNever;
  };
  for (std::uint32_t c = 0; c < hazard.closures.size(); ++c) {
    const ClosureSpec& closure = hazard.closures[c];
    double time = kNever;
    if (closure.at) {
      time = *closure.at;
    } else {
      time = reaches(closure.vertex, *closure.level);
      if (closure.target == ClosureTarget::link) {
        time = std::min(time, reaches(closure.other, *closure.level));
      }
    }
    if (time != kNever) {
      timeline.closures.push_back(ClosureEvent{time, c});
    }
  }
  std::stable_sort(timeline.closures.begin(), timeline.closures.end(),
                   [](const ClosureEvent& a, const ClosureEvent& b) { return a.time < b.time; });
}

} // namespace

void sample_hazard(const Experiment& experiment, World& world) {
  world.hazard.clear();
  const Scenario& scenario = experiment.scenario();
  if (scenario.hazard.is_frozen()) {
    return;
  }
  const ObservationModel& model = experiment.observations();
  const std::size_t n = experiment.graph().vertex_count();
  std::vector<int> levels(n);
  for (VertexIndex v = 0; v < n; ++v) {
    levels[v] = model.image(world.image(v)).mode;
  }
  if (scenario.hazard.is_static()) { // closures only: the levels stay those of the drawn images
    time_closures(scenario.hazard, levels, world.hazard);
    return;
  }
  const std::vector<int> start_levels = levels;
  const std::vector<LevelChange> changes = scenario.hazard.model == HazardModel::ignition_spread
                                               ? ignition_changes(experiment, world.run, levels)
                                               : linear_spread_changes(experiment, world.run, levels);
  for (VertexIndex v = 0; v < n; ++v) {
    if (levels[v] != start_levels[v]) { // a level at time 0 the drawn image does not show
      world.set_image(v, draw_image(experiment, world.run, v, 0, levels[v]));
    }
  }
  std::vector<std::uint32_t> versions(n, 0);
  for (const LevelChange& change : changes) {
    if (world.hazard.changes.empty() || world.hazard.changes.back().time != change.time) {
      world.hazard.group_begin.push_back(static_cast<std::uint32_t>(world.hazard.changes.size()));
    }
    const std::uint32_t version = ++versions[change.vertex];
    world.hazard.changes.push_back(HazardChange{change.time, change.vertex, change.level,
                                                draw_image(experiment, world.run, change.vertex, version, change.level),
                                                version});
  }
  time_closures(scenario.hazard, levels, world.hazard);
}

} // namespace hazsim
