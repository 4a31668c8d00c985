#pragma once
// A test planner with per-run metrics: it walks to a random out-neighbour (its own stream) and
// reports `calls` (its next_vertex calls), `draws` (the sum of the uniform numbers it drew: a
// double with every bit determined by the run's streams) and `steps_told` (the arcs end_mission
// said were walked). The three test the metric columns across threads, blocks and resumes.

#include "hazsim/planners/planner_registry.hpp"

#include <initializer_list>
#include <memory>

namespace hazsim::testing {

class MeteredPlanner final : public Planner {
public:
  void begin_mission(const MissionStart&) override { calls_ = 0, draws_ = 0, steps_told_ = -1; }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    ++calls_;
    const double u = query.random.uniform();
    draws_ += u;
    const auto arcs = query.graph.out_arcs(query.current);
    return query.graph.arc(arcs[static_cast<std::size_t>(u * static_cast<double>(arcs.size()))]).target;
  }
  void end_mission(const MissionOutcome& outcome) override { steps_told_ = static_cast<double>(outcome.steps); }
  void report_metrics(std::span<double> values) const override {
    values[0] = calls_;
    values[1] = draws_;
    values[2] = steps_told_;
  }

private:
  double calls_ = 0, draws_ = 0, steps_told_ = -1;
};

inline void register_metered_planner(PlannerRegistry& registry, const std::string& name = "metered") {
  registry.add(name, "a random walk that reports per-run metrics", {},
               [](const PlannerParameters&) { return std::make_unique<MeteredPlanner>(); }, {},
               {{"calls", "next_vertex calls"},
                {"draws", "the sum of its uniform draws"},
                {"steps_told", "arcs walked, as end_mission was told"}});
}

//! The built-in planners and the metered one under each of `names`.
inline PlannerRegistry builtins_and_metered(std::initializer_list<const char*> names = {"metered"}) {
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  for (const char* name : names) {
    register_metered_planner(registry, name);
  }
  return registry;
}

//! A [[planners]] table of the metered planner.
inline constexpr const char* kMeteredPlanner = R"(
[[planners]]
name = "metered"
modalities = ["no-sensor", "VL-2"]
)";

} // namespace hazsim::testing
