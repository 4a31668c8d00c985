// The cost of one replan of the risk-aware planner (weights −log ŝ, one search from the exits,
// the best successor), on the school map of scenarios/iros22.toml and on generated grids: every
// weight new each time (BM_ReplanSchool, BM_ReplanGrid), and replaying the replans of missions,
// where each replan follows the observation of the new vertex's out-neighbours
// (BM_ReplanMission*/full and /incremental: the two values of the planner's `search`).

#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <span>

namespace {

using namespace hazsim;

Scenario school_scenario() {
  const auto file = paths::home_directory() / "scenarios" / "iros22.toml";
  return load_scenario(file, PlannerRegistry::with_builtins());
}

Graph school() { return school_scenario().graph; }

// An R × C grid with exits at the two ends of the first row.
Graph grid(std::uint32_t rows, std::uint32_t columns) {
  GraphBuilder builder("grid", false);
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < columns; ++c) {
      Vertex vertex;
      vertex.id = std::to_string(r * columns + c);
      vertex.has_position = true;
      vertex.x = c;
      vertex.y = r;
      vertex.exit = r == 0 && (c == 0 || c + 1 == columns);
      builder.add_vertex(std::move(vertex), "");
    }
  }
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < columns; ++c) {
      const std::string id = std::to_string(r * columns + c);
      if (c + 1 < columns) {
        builder.add_link(id, std::to_string(r * columns + c + 1), std::nullopt, "");
      }
      if (r + 1 < rows) {
        builder.add_link(id, std::to_string((r + 1) * columns + c), std::nullopt, "");
      }
    }
  }
  return std::move(builder).build();
}

// Beliefs as a mission has them part-way: some vertices observed, the rest at the prior.
std::vector<double> survival_estimates(std::size_t n, int tau) {
  std::vector<double> survival(n, tau / 5.0);
  RandomStream random(1, RandomPurpose::test);
  for (std::size_t v = 0; v < n; v += 3) {
    survival[v] = random.uniform();
  }
  return survival;
}

void replan(benchmark::State& state, const Graph& graph) {
  RiskAwarePlanner planner;
  const std::vector<double> survival = survival_estimates(graph.vertex_count(), 3);
  const std::vector<DangerPmf> beliefs(graph.vertex_count());
  RandomStream random(1, RandomPurpose::planner);
  const VertexIndex start = static_cast<VertexIndex>(graph.vertex_count() / 2);
  planner.begin_mission(MissionStart{graph, start, 3, graph.exits()});
  std::uint64_t revision = 0;
  for (auto _ : state) {
    // A new revision each time: the planner cannot reuse its last search.
    const PlanningQuery query{graph, start, beliefs, survival, ++revision, 3, graph.exits(), 0, random};
    benchmark::DoNotOptimize(planner.next_vertex(query));
  }
  state.counters["vertices"] = static_cast<double>(graph.vertex_count());
}

void BM_ReplanSchool(benchmark::State& state) {
  static const Graph graph = school();
  replan(state, graph);
}
BENCHMARK(BM_ReplanSchool)->Unit(benchmark::kMicrosecond);

void BM_ReplanGrid(benchmark::State& state) {
  const auto side = static_cast<std::uint32_t>(state.range(0));
  const Graph graph = grid(side, side);
  replan(state, graph);
}
BENCHMARK(BM_ReplanGrid)->Arg(32)->Arg(100)->Arg(317)->Unit(benchmark::kMicrosecond);

// Replans recorded from missions: where the team stood and which estimates ŝ had changed since
// the previous replan (the out-neighbours it had just observed for the first time).
struct ReplanSequence {
  struct Replan {
    VertexIndex current;
    std::size_t first_change;
    std::size_t change_count;
    bool mission_start;
  };
  std::vector<Replan> replans;
  std::vector<VertexIndex> changed; // all replans' changes, in order
  std::vector<double> survival;     // the new ŝ of each change
  double prior = 0.6;               // ŝ of an unobserved vertex (τ = 3 of 5 under a uniform belief)
};

// Missions from the starts in turn with the incremental planner (the search the tests check against the full
// one): the team observes the out-neighbours it has not seen (ŝ uniform on [0, 1)), replans and
// walks; at an exit, a dead end or a step cap the next mission starts with fresh beliefs.
ReplanSequence record_missions(const Graph& graph, const std::vector<VertexIndex>& starts, std::size_t count) {
  ReplanSequence sequence;
  const std::size_t n = graph.vertex_count();
  const std::uint64_t step_cap = 10 * static_cast<std::uint64_t>(std::sqrt(static_cast<double>(n))) + 100;
  std::vector<double> survival(n, sequence.prior);
  std::vector<std::uint8_t> observed(n, 0);
  const std::vector<DangerPmf> beliefs(n);
  RandomStream random(2, RandomPurpose::test);
  RiskAwarePlanner planner(RiskAwarePlanner::kDefaultEpsilon, SearchMode::incremental);
  VertexIndex current = starts.front();
  std::size_t missions = 0;
  bool mission_start = true;
  std::uint64_t steps = 0;
  std::uint64_t revision = 0;
  std::size_t mission_first_change = 0;
  while (sequence.replans.size() < count) {
    if (mission_start) {
      for (std::size_t i = mission_first_change; i < sequence.changed.size(); ++i) {
        survival[sequence.changed[i]] = sequence.prior;
        observed[sequence.changed[i]] = 0;
      }
      mission_first_change = sequence.changed.size();
      current = starts[missions++ % starts.size()];
      planner.begin_mission(MissionStart{graph, current, 3, graph.exits()});
      steps = 0;
    }
    const std::size_t first = sequence.changed.size();
    for (ArcIndex a : graph.out_arcs(current)) {
      const VertexIndex w = graph.arc(a).target;
      if (!observed[w]) {
        observed[w] = 1;
        survival[w] = random.uniform();
        sequence.changed.push_back(w);
        sequence.survival.push_back(survival[w]);
      }
    }
    const std::size_t changes = sequence.changed.size() - first;
    revision += changes > 0 || mission_start ? 1 : 0;
    const PlanningQuery query{graph,  current, beliefs, survival, revision, 3, graph.exits(), steps,
                              random, std::span<const VertexIndex>(sequence.changed).subspan(first, changes),
                              mission_start};
    sequence.replans.push_back({current, first, changes, mission_start});
    const VertexIndex next = planner.next_vertex(query);
    mission_start = next == kNoVertex || graph.is_exit(next) || ++steps >= step_cap;
    current = next;
  }
  return sequence;
}

// Replays the sequence through a planner with `mode`, one replan per iteration.
void replay_missions(benchmark::State& state, const Graph& graph, const ReplanSequence& sequence, SearchMode mode) {
  RiskAwarePlanner planner(RiskAwarePlanner::kDefaultEpsilon, mode);
  const std::size_t n = graph.vertex_count();
  std::vector<double> survival(n, sequence.prior);
  const std::vector<DangerPmf> beliefs(n);
  RandomStream random(1, RandomPurpose::planner);
  std::uint64_t revision = 0;
  std::size_t next = 0;
  std::size_t mission_first_change = 0;
  for (auto _ : state) {
    const ReplanSequence::Replan& replan = sequence.replans[next];
    if (replan.mission_start) {
      for (std::size_t i = mission_first_change; i < replan.first_change; ++i) { // undo the last mission
        survival[sequence.changed[i]] = sequence.prior;
      }
      mission_first_change = replan.first_change;
      planner.begin_mission(MissionStart{graph, replan.current, 3, graph.exits()});
    }
    for (std::size_t i = replan.first_change; i < replan.first_change + replan.change_count; ++i) {
      survival[sequence.changed[i]] = sequence.survival[i];
    }
    revision += replan.change_count > 0 || replan.mission_start ? 1 : 0;
    const PlanningQuery query{
        graph,  replan.current, beliefs, survival, revision, 3, graph.exits(), 0,
        random, std::span<const VertexIndex>(sequence.changed).subspan(replan.first_change, replan.change_count),
        replan.mission_start};
    benchmark::DoNotOptimize(planner.next_vertex(query));
    if (++next == sequence.replans.size()) { // around again: the first replan starts a mission
      next = 0;
      for (std::size_t i = mission_first_change; i < sequence.changed.size(); ++i) {
        survival[sequence.changed[i]] = sequence.prior;
      }
      mission_first_change = 0;
    }
  }
  state.counters["vertices"] = static_cast<double>(n);
  state.counters["missions"] = static_cast<double>(
      std::count_if(sequence.replans.begin(), sequence.replans.end(), [](const auto& r) { return r.mission_start; }));
}

void BM_ReplanMissionSchool(benchmark::State& state, SearchMode mode) {
  static const Scenario scenario = school_scenario();
  static const ReplanSequence sequence = record_missions(scenario.graph, scenario.starts, 20000);
  const Graph& graph = scenario.graph;
  replay_missions(state, graph, sequence, mode);
}
BENCHMARK_CAPTURE(BM_ReplanMissionSchool, full, SearchMode::full)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ReplanMissionSchool, incremental, SearchMode::incremental)->Unit(benchmark::kMicrosecond);

// Replans recorded per grid: fewer on the large grids, whose missions start with a long first search.
constexpr std::size_t kShortSequence = 20000;
constexpr std::size_t kLongSequence = 4000;

// A side × side grid_map (four doors), missions from the centre. The sequence is recorded once per
// size and shared by both modes.
void BM_ReplanMissionGrid(benchmark::State& state, SearchMode mode) {
  static std::map<std::int64_t, std::pair<Graph, ReplanSequence>> made;
  const std::int64_t side = state.range(0);
  auto found = made.find(side);
  if (found == made.end()) {
    made.clear(); // one size at a time: a 10⁶-vertex grid is large
    const GridSpec spec{static_cast<std::uint32_t>(side), static_cast<std::uint32_t>(side), 1.0};
    Graph graph = grid_map(spec);
    ReplanSequence sequence =
        record_missions(graph, {grid_centre(spec)}, side <= 100 ? kShortSequence : kLongSequence);
    found = made.emplace(side, std::make_pair(std::move(graph), std::move(sequence))).first;
  }
  replay_missions(state, found->second.first, found->second.second, mode);
}
BENCHMARK_CAPTURE(BM_ReplanMissionGrid, full, SearchMode::full)
    ->Arg(32)->Arg(100)->Arg(317)->Arg(1000)->Unit(benchmark::kMicrosecond);
// The incremental search replays each whole sequence once (its first replan of a mission costs
// about a full search, so fewer iterations than the sequence would weigh that one too much); the
// full search costs the same on every replan and runs as long as Google Benchmark decides.
BENCHMARK_CAPTURE(BM_ReplanMissionGrid, incremental, SearchMode::incremental)
    ->Arg(32)->Arg(100)->Iterations(kShortSequence)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ReplanMissionGrid, incremental, SearchMode::incremental)
    ->Arg(317)->Arg(1000)->Iterations(kLongSequence)->Unit(benchmark::kMicrosecond);

} // namespace
