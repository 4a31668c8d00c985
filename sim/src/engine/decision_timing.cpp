#include "hazsim/engine/decision_timing.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"

#include <algorithm>
#include <chrono>

namespace hazsim {
namespace {

// Passes every call on to the planner it wraps, timing next_vertex.
class TimedPlanner final : public Planner {
public:
  explicit TimedPlanner(Planner& inner) : inner_(inner) {}
  void begin_mission(const MissionStart& start) override { inner_.begin_mission(start); }
  void end_mission(const MissionOutcome& outcome) override { inner_.end_mission(outcome); }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    const auto started = std::chrono::steady_clock::now();
    const VertexIndex next = inner_.next_vertex(query);
    elapsed_ += std::chrono::steady_clock::now() - started;
    ++decisions_;
    return next;
  }
  std::uint64_t decisions() const { return decisions_; }
  double seconds() const { return std::chrono::duration<double>(elapsed_).count(); }

private:
  Planner& inner_;
  std::chrono::steady_clock::duration elapsed_{};
  std::uint64_t decisions_ = 0;
};

} // namespace

DecisionTiming time_decisions(const Experiment& experiment, const PlannerRegistry& registry, std::size_t cell,
                              std::uint64_t runs) {
  const std::unique_ptr<Planner> planner =
      make_planner(registry, experiment.scenario().planners[experiment.cells()[cell].planner]);
  TimedPlanner timed(*planner);
  MissionWorkspace workspace;
  World world;
  DecisionTiming timing;
  timing.missions = std::min<std::uint64_t>(runs, experiment.scenario().runs);
  for (std::uint64_t run = 0; run < timing.missions; ++run) {
    sample_world(experiment, run, world);
    simulate_mission(experiment, cell, world, timed, workspace);
  }
  timing.decisions = timed.decisions();
  timing.seconds = timed.seconds();
  return timing;
}

} // namespace hazsim
