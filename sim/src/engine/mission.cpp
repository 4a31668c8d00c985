#include "hazsim/engine/mission.hpp"

#include "hazsim/engine/mission_stepper.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment.hpp"

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/core/rng.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hazsim {

namespace {

// A planner leading a stepped mission. Every call into the planner's own code is guarded: an
// exception from it becomes a PlannerError naming the planner, the run, the step and where the
// team was, so a bug in a plug-in is reported as the plug-in's, not as an internal error of hazsim.
class PlannerDriver {
public:
  PlannerDriver(const Experiment& experiment, std::size_t cell, const MissionStepper& stepper, Planner& planner)
      : experiment_(experiment), cell_(experiment.cells()[cell]),
        spec_(experiment.scenario().planners[cell_.planner]), stepper_(stepper), planner_(planner) {}

  template <class Call> void guarded(std::string_view what, Call&& call) const {
    try {
      call();
    } catch (const PlannerError&) {
      throw;
    } catch (const std::exception& error) {
      throw PlannerError(fmt::format("{} failed in {} at run {}, step {} (vertex '{}', {}, τ={}): {}",
                                     stepper_.planner_description(), what, stepper_.start().run,
                                     stepper_.record().steps, experiment_.graph().vertex(stepper_.current()).id,
                                     cell_.modality.name(), cell_.tau, error.what()));
    }
  }

  void report_metrics(std::span<double> metrics) const {
    std::fill(metrics.begin(), metrics.end(), 0.0);
    guarded("report_metrics", [&] { planner_.report_metrics(metrics); });
    for (std::size_t k = 0; k < metrics.size(); ++k) {
      if (!std::isfinite(metrics[k])) {
        throw PlannerError(fmt::format("{} reported metric '{}' = {} at run {} ({}, τ={}): metrics must be finite",
                                       stepper_.planner_description(), spec_.metrics[k].name, metrics[k],
                                       stepper_.start().run, cell_.modality.name(), cell_.tau));
      }
    }
  }

private:
  const Experiment& experiment_;
  const Cell& cell_;
  const PlannerSpec& spec_;
  const MissionStepper& stepper_;
  Planner& planner_;
};

} // namespace

MissionRecord simulate_mission(const Experiment& experiment, std::size_t cell, const World& world, Planner& planner,
                               MissionWorkspace& workspace, std::vector<TraceEntry>* trace, std::span<double> metrics) {
  const PlannerSpec& spec = experiment.scenario().planners[experiment.cells()[cell].planner];
  if (!metrics.empty() && metrics.size() != spec.metrics.size()) {
    throw std::logic_error(fmt::format("simulate_mission: {} metric values for the {} metrics of planner '{}'",
                                       metrics.size(), spec.metrics.size(), spec.label));
  }
  MissionStepper stepper(experiment, cell, world, workspace, trace);
  const PlannerDriver driver(experiment, cell, stepper, planner);
  driver.guarded("begin_mission", [&] { planner.begin_mission(stepper.start()); });
  while (const PlanningQuery* query = stepper.next_decision()) {
    VertexIndex next = kNoVertex;
    driver.guarded("next_vertex", [&] { next = planner.next_vertex(*query); });
    std::optional<DecisionExplanation> explanation;
    if (trace) { // explain() may recompute, so it is asked only for a trace
      driver.guarded("explain", [&] { explanation = planner.explain(*query); });
    }
    stepper.choose(next, std::move(explanation));
  }
  driver.guarded("end_mission", [&] { planner.end_mission(stepper.outcome()); });
  if (!metrics.empty()) {
    driver.report_metrics(metrics);
  }
  return stepper.record();
}

std::unique_ptr<Planner> make_planner(const PlannerRegistry& registry, const PlannerSpec& spec) {
  try {
    return registry.create(spec.name, spec.parameters);
  } catch (const std::exception& error) {
    throw PlannerError(fmt::format("planner '{}' ({}) could not be made: {}", spec.label, spec.name, error.what()));
  }
}

MissionRecord replay_mission(const Experiment& experiment, const PlannerRegistry& registry, std::size_t cell,
                             std::uint64_t run, std::vector<TraceEntry>* trace, std::vector<double>* metrics) {
  const PlannerSpec& spec = experiment.scenario().planners[experiment.cells()[cell].planner];
  const std::unique_ptr<Planner> planner = make_planner(registry, spec);
  World world;
  sample_world(experiment, run, world);
  MissionWorkspace workspace;
  if (metrics) {
    metrics->assign(spec.metrics.size(), 0.0);
  }
  return simulate_mission(experiment, cell, world, *planner, workspace, trace,
                          metrics ? std::span<double>(*metrics) : std::span<double>());
}

std::string format_trace(const Experiment& experiment, const std::vector<TraceEntry>& trace) {
  std::string text;
  for (const TraceEntry& entry : trace) {
    const Event& event = entry.event;
    text += fmt::format("t={:9.3f}  #{:<4} {:<9} {:<6} {}\n", event.time, event.sequence, event_name(event.kind),
                        event.vertex == kNoVertex ? "-" : experiment.graph().vertex(event.vertex).id, entry.detail);
  }
  return text;
}

} // namespace hazsim
