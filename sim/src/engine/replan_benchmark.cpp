#include "hazsim/engine/replan_benchmark.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <memory>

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

namespace {
// Nanoseconds per call of `calls` calls that took `seconds` (0 without calls).
double per_call(double seconds, std::size_t calls) {
  return calls > 0 ? seconds * 1e9 / static_cast<double>(calls) : 0;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

// Per-round figures, each a vector over rounds.
struct Rounds {
  std::vector<double> full, cold, warm, limit, posed, start, start_limit;
  std::vector<double> ratio, ratio_cold, ratio_limit;
};

struct RoundsOutcome {
  Rounds rounds;
  std::size_t disagreements = 0, limit_disagreements = 0, compared = 0, starts = 0;
  std::uint64_t expanded = 0; // by the warm search in the last round
};

// Every round poses the same first `limit` calls to the full search, a fresh incremental one, the
// warm one and the yardstick, one after the other, so each ratio is paired within the round.
RoundsOutcome replay_rounds(const ReplanRecording& recording, const Graph& graph,
                            const std::function<std::unique_ptr<Planner>()>& fresh, Planner& full, Planner& warm,
                            Planner* limit_planner, std::uint64_t seed, std::size_t limit, int count) {
  const auto expansions = [](const Planner& planner) {
    const auto* risk_aware = dynamic_cast<const RiskAwarePlanner*>(&planner);
    return risk_aware ? risk_aware->search_expansions() : 0;
  };
  RoundsOutcome outcome;
  Rounds& rounds = outcome.rounds;
  for (int round = 0; round < count; ++round) {
    const ReplayOutcome by_full = replay_calls(recording, graph, full, seed, limit);
    // The incremental search cold: a fresh planner on the same calls, so its first search of each τ
    // is among them.
    const auto cold = fresh();
    const ReplayOutcome by_cold = replay_calls(recording, graph, *cold, seed, limit);
    const std::uint64_t expansions_before = expansions(warm);
    const ReplayOutcome by_warm = replay_calls(recording, graph, warm, seed, limit);
    outcome.expanded = expansions(warm) - expansions_before;
    RecordedAnswers recorded(recording);
    const ReplayOutcome posed = replay_calls(recording, graph, recorded, seed, limit);
    const std::size_t calls = by_full.answers.size();
    for (std::size_t i = 0; i < calls; ++i) {
      outcome.disagreements +=
          by_full.answers[i] == by_cold.answers[i] && by_full.answers[i] == by_warm.answers[i] ? 0 : 1;
    }
    rounds.full.push_back(per_call(by_full.seconds, calls));
    rounds.cold.push_back(per_call(by_cold.seconds, calls));
    rounds.warm.push_back(per_call(by_warm.seconds, calls));
    rounds.posed.push_back(per_call(posed.seconds, calls));
    rounds.start.push_back(per_call(by_warm.start_seconds, by_warm.starts));
    rounds.ratio.push_back(rounds.warm.back() > 0 ? rounds.full.back() / rounds.warm.back() : 0);
    rounds.ratio_cold.push_back(rounds.cold.back() > 0 ? rounds.full.back() / rounds.cold.back() : 0);
    outcome.starts = by_warm.starts;
    outcome.compared = calls;
    if (limit_planner) {
      const ReplayOutcome by_limit = replay_calls(recording, graph, *limit_planner, seed, limit);
      for (std::size_t i = 0; i < calls; ++i) {
        outcome.limit_disagreements += by_limit.answers[i] == by_full.answers[i] ? 0 : 1;
      }
      rounds.limit.push_back(per_call(by_limit.seconds, calls));
      rounds.start_limit.push_back(per_call(by_limit.start_seconds, by_limit.starts));
      rounds.ratio_limit.push_back(rounds.limit.back() > 0 ? rounds.warm.back() / rounds.limit.back() : 0);
    }
  }
  return outcome;
}
} // namespace

ReplanComparison compare_replan_searches(const ReplanRecording& recording, const Graph& graph,
                                         const PlannerRegistry& registry, PlannerParameters parameters,
                                         std::uint64_t seed, const ReplanBenchSettings& settings) {
  ReplanComparison comparison;
  comparison.replans = recording.calls().size();
  comparison.missions = recording.missions();
  comparison.rounds = std::max(1, settings.rounds);
  const auto make = [&](const char* search) {
    parameters.set("search", std::string(search));
    return registry.create("risk-aware", registry.resolve("risk-aware", parameters));
  };
  const auto full = make("full");
  const auto warm = make("incremental");
  // As in a sweep after its first runs: a planner that has answered every recorded call (timed,
  // as the incremental search over all of them), so each τ's first search is done and
  // checkpointed, then answers the compared calls again, each mission rolling back to its checkpoint.
  const ReplayOutcome every_call = replay_calls(recording, graph, *warm, seed);
  if (settings.limit) {
    replay_calls(recording, graph, *settings.limit, seed); // warmed alike
  }
  const auto first_search = make("incremental");
  comparison.first_search_ns = replay_calls(recording, graph, *first_search, seed, 1).seconds * 1e9;
  const std::size_t limit = settings.full_limit > 0 ? settings.full_limit : comparison.replans;
  const RoundsOutcome measured =
      replay_rounds(recording, graph, [&] { return make("incremental"); }, *full, *warm, settings.limit, seed, limit,
                    comparison.rounds);
  const Rounds& rounds = measured.rounds;
  comparison.starts = measured.starts;
  comparison.compared = measured.compared;
  if (comparison.compared == 0 || comparison.replans == 0) {
    return comparison;
  }
  for (std::size_t i = 0; i < comparison.compared; ++i) {
    const RecordedCall& call = recording.calls()[i];
    comparison.new_beliefs +=
        call.starts_mission || i == 0 || call.belief_revision != recording.calls()[i - 1].belief_revision ? 1 : 0;
  }
  std::size_t as_recorded = 0;
  for (std::size_t i = 0; i < comparison.replans; ++i) {
    as_recorded += every_call.answers[i] == recording.calls()[i].answer ? 1 : 0;
  }
  const double posed_calls = static_cast<double>(comparison.compared) * comparison.rounds;
  comparison.full_ns = median(rounds.full);
  comparison.incremental_ns = median(rounds.warm);
  comparison.ratio = median(rounds.ratio);
  comparison.incremental_cold_ns = median(rounds.cold);
  comparison.ratio_cold = median(rounds.ratio_cold);
  comparison.incremental_all_ns = per_call(every_call.seconds, comparison.replans);
  comparison.ratio_all = comparison.incremental_all_ns > 0 ? comparison.full_ns / comparison.incremental_all_ns : 0;
  comparison.overhead_ns = median(rounds.posed);
  comparison.agreement = 1.0 - static_cast<double>(measured.disagreements) / posed_calls;
  comparison.touched_mean = static_cast<double>(measured.expanded) / static_cast<double>(comparison.compared);
  comparison.recorded_agreement = static_cast<double>(as_recorded) / static_cast<double>(comparison.replans);
  comparison.start_ns = median(rounds.start);
  if (settings.limit) {
    comparison.limit_ns = median(rounds.limit);
    comparison.ratio_limit = median(rounds.ratio_limit);
    comparison.start_limit_ns = median(rounds.start_limit);
    comparison.limit_agreement = 1.0 - static_cast<double>(measured.limit_disagreements) / posed_calls;
  }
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
