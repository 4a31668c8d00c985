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

namespace {
// Answers each call as recorded, searching nothing: what posing the calls costs by itself.
class RecordedAnswers final : public Planner {
public:
  explicit RecordedAnswers(const ReplanRecording& recording) : recording_(recording) {}
  VertexIndex next_vertex(const PlanningQuery& query) override {
    (void)query;
    return recording_.calls()[next_++].answer;
  }

private:
  const ReplanRecording& recording_;
  std::size_t next_ = 0;
};
} // namespace

ReplanComparison compare_replan_searches(const ReplanRecording& recording, const Graph& graph,
                                         const PlannerRegistry& registry, PlannerParameters parameters,
                                         std::uint64_t seed, std::size_t full_limit) {
  ReplanComparison comparison;
  comparison.replans = recording.calls().size();
  comparison.missions = recording.missions();
  const auto make = [&](const char* search) {
    parameters.set("search", std::string(search));
    return registry.create("risk-aware", registry.resolve("risk-aware", parameters));
  };
  const auto full = make("full");
  const auto cold = make("incremental");
  const auto warm = make("incremental");
  const auto expansions = [](const Planner& planner) {
    const auto* risk_aware = dynamic_cast<const RiskAwarePlanner*>(&planner);
    return risk_aware ? risk_aware->search_expansions() : 0;
  };
  const ReplayOutcome by_full = replay_calls(recording, graph, *full, seed, full_limit);
  // The incremental search cold: a fresh planner on the same calls, so its first search of each τ
  // is among them.
  const ReplayOutcome by_cold = replay_calls(recording, graph, *cold, seed, full_limit);
  // Then as in a sweep after its first runs: a planner that has answered every recorded call
  // (timed, as the incremental search over all of them), so each τ's first search is done and
  // checkpointed, answers the same calls again, each mission rolling back to its checkpoint.
  const ReplayOutcome every_call = replay_calls(recording, graph, *warm, seed);
  const std::uint64_t expansions_before = expansions(*warm);
  const ReplayOutcome by_warm = replay_calls(recording, graph, *warm, seed, full_limit);
  const std::uint64_t expanded = expansions(*warm) - expansions_before;
  const auto first_search = make("incremental");
  comparison.first_search_ns = replay_calls(recording, graph, *first_search, seed, 1).seconds * 1e9;
  RecordedAnswers recorded(recording);
  const ReplayOutcome posed = replay_calls(recording, graph, recorded, seed, full_limit);
  comparison.compared = by_full.answers.size();
  if (comparison.compared == 0 || comparison.replans == 0) {
    return comparison;
  }
  std::size_t same = 0;
  for (std::size_t i = 0; i < comparison.compared; ++i) {
    same += by_full.answers[i] == by_cold.answers[i] && by_full.answers[i] == by_warm.answers[i] ? 1 : 0;
    const RecordedCall& call = recording.calls()[i];
    comparison.new_beliefs +=
        call.starts_mission || i == 0 || call.belief_revision != recording.calls()[i - 1].belief_revision ? 1 : 0;
  }
  std::size_t as_recorded = 0;
  for (std::size_t i = 0; i < comparison.replans; ++i) {
    as_recorded += every_call.answers[i] == recording.calls()[i].answer ? 1 : 0;
  }
  const auto per_call = [](double seconds, std::size_t calls) { return seconds * 1e9 / static_cast<double>(calls); };
  const auto ratio = [&](double ns) { return ns > 0 ? comparison.full_ns / ns : 0; };
  comparison.full_ns = per_call(by_full.seconds, comparison.compared);
  comparison.incremental_ns = per_call(by_warm.seconds, comparison.compared);
  comparison.ratio = ratio(comparison.incremental_ns);
  comparison.incremental_cold_ns = per_call(by_cold.seconds, comparison.compared);
  comparison.ratio_cold = ratio(comparison.incremental_cold_ns);
  comparison.incremental_all_ns = per_call(every_call.seconds, comparison.replans);
  comparison.ratio_all = ratio(comparison.incremental_all_ns);
  comparison.overhead_ns = per_call(posed.seconds, comparison.compared);
  comparison.agreement = static_cast<double>(same) / static_cast<double>(comparison.compared);
  comparison.touched_mean = static_cast<double>(expanded) / static_cast<double>(comparison.compared);
  comparison.recorded_agreement = static_cast<double>(as_recorded) / static_cast<double>(comparison.replans);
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
