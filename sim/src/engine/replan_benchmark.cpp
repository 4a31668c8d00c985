#include "hazsim/engine/replan_benchmark.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <limits>

namespace hazsim {

ReplanRecording record_risk_aware_replans(const Experiment& experiment, const PlannerRegistry& registry,
                                          std::uint64_t runs) {
  const Graph& graph = experiment.graph();
  ReplanRecording recording(graph.vertex_count(), graph.exits());
  MissionWorkspace workspace;
  World world;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    const PlannerSpec& spec = experiment.scenario().planners[experiment.cells()[cell].planner];
    if (spec.name != "risk-aware") continue;
    const std::unique_ptr<Planner> planner = make_planner(registry, spec);
    RecordingPlanner recorder(*planner, recording);
    for (std::uint64_t run = 0; run < runs; ++run) {
      sample_world(experiment, run, world);
      simulate_mission(experiment, cell, world, recorder, workspace);
    }
  }
  return recording;
}

ReplanComparison compare_replan_searches(const ReplanRecording& recording, const Graph& graph,
                                         const PlannerRegistry& registry, PlannerParameters parameters,
                                         std::uint64_t seed, std::size_t full_limit) {
  ReplanComparison comparison;
  comparison.replans = recording.calls().size();
  comparison.missions = recording.missions();
  parameters.set("search", std::string("incremental"));
  const auto incremental = registry.create("risk-aware", registry.resolve("risk-aware", parameters));
  parameters.set("search", std::string("full"));
  const auto full = registry.create("risk-aware", registry.resolve("risk-aware", parameters));
  const ReplayOutcome by_full = replay_calls(recording, graph, *full, seed, full_limit);
  // Both searches are timed on the same calls (the first ones hold more mission starts, which are
  // whole searches for both); the incremental one then answers every call, for the agreement with
  // what was recorded.
  const auto* risk_aware = dynamic_cast<const RiskAwarePlanner*>(incremental.get());
  const std::uint64_t expansions_before = risk_aware ? risk_aware->search_expansions() : 0;
  const ReplayOutcome by_incremental = replay_calls(recording, graph, *incremental, seed, full_limit);
  const std::uint64_t expansions = risk_aware ? risk_aware->search_expansions() - expansions_before : 0;
  const ReplayOutcome every_call = by_incremental.answers.size() == comparison.replans
                                       ? by_incremental
                                       : replay_calls(recording, graph, *incremental, seed);
  comparison.compared = by_full.answers.size();
  if (comparison.compared == 0 || comparison.replans == 0) {
    return comparison;
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < comparison.compared; ++i) {
    same += by_full.answers[i] == by_incremental.answers[i] ? 1 : 0;
    const RecordedCall& call = recording.calls()[i];
    comparison.new_beliefs +=
        call.starts_mission || i == 0 || call.belief_revision != recording.calls()[i - 1].belief_revision ? 1 : 0;
  }
  std::size_t as_recorded = 0;
  for (std::size_t i = 0; i < comparison.replans; ++i) {
    as_recorded += every_call.answers[i] == recording.calls()[i].answer ? 1 : 0;
  }
  const auto count = [](std::size_t n) { return static_cast<double>(n); };
  comparison.full_ns = by_full.seconds * 1e9 / count(comparison.compared);
  comparison.incremental_ns = by_incremental.seconds * 1e9 / count(comparison.compared);
  comparison.ratio = comparison.incremental_ns > 0 ? comparison.full_ns / comparison.incremental_ns : 0;
  comparison.incremental_all_ns = every_call.seconds * 1e9 / count(comparison.replans);
  comparison.ratio_all = comparison.incremental_all_ns > 0 ? comparison.full_ns / comparison.incremental_all_ns : 0;
  comparison.agreement = count(same) / count(comparison.compared);
  comparison.touched_mean = static_cast<double>(expansions) / count(comparison.compared);
  comparison.recorded_agreement = count(as_recorded) / count(comparison.replans);
  return comparison;
}

} // namespace hazsim

namespace hazsim {
namespace {
// The non-exit vertex whose way to the nearest exit has the most arcs (breadth-first from all
// exits over the reversed arcs); the lowest index among equals.
VertexIndex farthest_from_exits(const Graph& graph) {
  std::vector<std::uint32_t> hops(graph.vertex_count(), std::numeric_limits<std::uint32_t>::max());
  std::vector<VertexIndex> queue(graph.exits().begin(), graph.exits().end());
  for (VertexIndex exit : queue) hops[exit] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const VertexIndex w = queue[head];
    for (ArcIndex a : graph.in_arcs(w)) {
      const VertexIndex u = graph.arc(a).source;
      if (hops[u] == std::numeric_limits<std::uint32_t>::max()) {
        hops[u] = hops[w] + 1;
        queue.push_back(u);
      }
    }
  }
  VertexIndex best = kNoVertex;
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    const bool reaches = hops[v] != std::numeric_limits<std::uint32_t>::max();
    if (!graph.is_exit(v) && reaches && (best == kNoVertex || hops[v] > hops[best])) best = v;
  }
  if (best == kNoVertex) {
    throw UsageError("bench replan: no vertex of the map other than an exit can reach an exit");
  }
  return best;
}
} // namespace

std::string replan_scenario_toml(const Graph& graph, const ReplanScenarioSpec& spec) {
  std::string burning, intact;
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    if (graph.is_exit(v)) continue; // the exits stay intact
    std::string& list = v % 10 == 1 ? burning : intact;
    list += fmt::format("{}{}", list.empty() ? "" : ", ", graph.vertex(v).id);
  }
  std::string text = fmt::format("name = \"replan-bench\"\nseed = 1\nruns = {}\ntaus = [{}]\n", spec.runs,
                                 fmt::join(spec.taus, ", "));
  text += spec.start_toml.empty() ? fmt::format("start = {}\n", graph.vertex(farthest_from_exits(graph)).id)
                                  : spec.start_toml + "\n";
  text += "\n" + spec.map_toml + "\n";
  if (!burning.empty()) {
    text += fmt::format("[[segments]]\nname = \"burning\"\nscenes = [\"TheFinalDestination/BurningRoom_111\"]\n"
                        "vertices = [{}]\n\n", burning);
  }
  text += "[[segments]]\nname = \"intact\"\nscenes = [\"Titanic/FancyInterior_59\"]\nvertices = \"remaining\"\n\n";
  std::vector<std::string> quoted;
  for (const std::string& m : spec.modalities) quoted.push_back("\"" + m + "\"");
  text += fmt::format("[[planners]]\nname = \"risk-aware\"\nmodalities = [{}]\n", fmt::join(quoted, ", "));
  return text;
}

} // namespace hazsim
