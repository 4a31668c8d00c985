#include "hazsim/engine/mission_trajectory.hpp"

#include "hazsim/engine/mission_closures.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <algorithm>
#include <limits>

namespace hazsim {

MissionTrajectory::MissionTrajectory(const Experiment& experiment, const World& world, int tau) {
  const Graph& graph = experiment.graph();
  const ObservationModel& model = experiment.observations();
  const std::size_t n = graph.vertex_count();
  const auto survival_of = [&](std::uint32_t image) { return survival_probability(model.image(image).truth, tau); };
  // Counting sort of the changes by vertex (they are by time within a vertex already).
  begin_.assign(n + 1, 0);
  for (const HazardChange& change : world.hazard.changes) {
    ++begin_[change.vertex + 1];
  }
  for (std::size_t v = 0; v < n; ++v) {
    begin_[v + 1] += begin_[v] + 1; // + the time-0 image
  }
  shown_.resize(begin_[n]);
  std::vector<std::uint32_t> next(begin_.begin(), begin_.end() - 1);
  for (VertexIndex v = 0; v < n; ++v) {
    shown_[next[v]++] = Shown{0.0, survival_of(world.image(v))};
  }
  for (const HazardChange& change : world.hazard.changes) {
    shown_[next[change.vertex]++] = Shown{change.time, survival_of(change.image)};
  }
  constexpr double kNever = std::numeric_limits<double>::infinity();
  vertex_closes_.assign(n, kNever);
  arc_closes_.assign(graph.arc_count(), kNever);
  const HazardSpec& spec = experiment.scenario().hazard;
  for (const ClosureEvent& event : world.hazard.closures) { // by time: the first closing counts
    const ClosureSpec& closure = spec.closures[event.closure];
    if (closure.target != ClosureTarget::link) {
      vertex_closes_[closure.vertex] = std::min(vertex_closes_[closure.vertex], event.time);
      continue;
    }
    for (const ArcIndex arc : link_arcs(graph, closure)) {
      arc_closes_[arc] = std::min(arc_closes_[arc], event.time);
    }
  }
}

double MissionTrajectory::survival(VertexIndex v, double time) const {
  // The last image shown at or before `time` (the first one is shown from 0).
  const auto first = shown_.begin() + begin_[v], last = shown_.begin() + begin_[v + 1];
  const auto after = std::upper_bound(first + 1, last, time, [](double t, const Shown& s) { return t < s.from; });
  return (after - 1)->survival;
}

} // namespace hazsim
