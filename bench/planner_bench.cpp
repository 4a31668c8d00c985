// The cost of one replan of the risk-aware planner (weights −log ŝ, one search from the exits,
// the best successor), on the school map of scenarios/iros22.toml and on generated grids.

#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/map/map_io.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

using namespace hazsim;

Graph school() {
  const auto file = paths::source_directory() / "scenarios" / "iros22.toml";
  return load_scenario(file, PlannerRegistry::with_builtins()).graph;
}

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

} // namespace
