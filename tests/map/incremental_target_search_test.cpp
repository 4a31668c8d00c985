// The incremental search against the full one: long replays of random belief changes on the school,
// generated grids and random graphs, checking cost, arcs, best successor and target after every
// replan; and whole missions of the risk-aware planner with search = "full" and "incremental".

#include "hazsim/map/incremental_target_search.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/map/path_search.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>
#include <string>
#include <vector>

namespace hazsim {
namespace {

// Weights as the risk-aware planner makes them. Half come from a few values shared by many vertices
// (the prior's τ/5, certainty, the ε clamp), so exact ties between paths are common.
double random_weight(RandomStream& random) {
  static const double kShared[] = {0.0, -std::log(0.2), -std::log(0.4), -std::log(0.6), -std::log(0.8),
                                   -std::log(1e-6)};
  if (random.below(2) == 0) {
    return kShared[random.below(6)];
  }
  return -std::log(std::max(random.uniform(), 1e-6));
}

// The first disagreement between the two searches at v (cost, arcs, target) or "".
std::string compare_vertex(const Graph& graph, const TargetSearch& full, IncrementalTargetSearch& incremental,
                           VertexIndex v) {
  if (incremental.cost(v) != full.cost(v) || incremental.arcs(v) != full.arcs(v) ||
      incremental.target(v) != full.target(v)) {
    return fmt::format("vertex {}: incremental ({}, {}, exit {}), full ({}, {}, exit {})", graph.vertex(v).id,
                       incremental.cost(v), incremental.arcs(v), incremental.target(v), full.cost(v), full.arcs(v),
                       full.target(v));
  }
  return "";
}

struct ReplayCounts {
  std::uint64_t replans = 0;
  std::uint64_t successor_changes = 0; // replans whose answer differed from the previous one at that vertex
  std::uint64_t restores = 0;           // missions begun by rolling back to the checkpoint
};

// `replans` replans on `graph`: each changes the weights of 1–3 vertices (one in 40 changes a
// tenth of the map), updates the incremental search, reruns the full one, and compares the
// current vertex, its out-neighbours and its best successor (every vertex when `check_all`). The
// team walks along best successors; at an exit or a dead end a new mission starts somewhere else,
// from a fresh search, from the last checkpoint (restored) or from where the last one left off.
ReplayCounts replay(const Graph& graph, std::uint64_t seed, std::uint64_t replans, bool check_all) {
  ReplayCounts counts;
  const std::size_t n = graph.vertex_count();
  RandomStream random(seed, RandomPurpose::test, n);
  std::vector<double> weight(n);
  for (double& w : weight) {
    w = random_weight(random);
  }
  TargetSearch full;
  IncrementalTargetSearch incremental;
  incremental.reset(graph, weight, graph.exits());
  auto current = static_cast<VertexIndex>(random.below(n));
  std::vector<VertexIndex> changed;
  std::vector<double> checkpoint_weight; // the weights at the checkpoint; empty when there is none
  for (std::uint64_t replan = 0; replan < replans; ++replan) {
    changed.clear();
    const std::uint64_t count = random.below(40) == 0 ? std::max<std::uint64_t>(1, n / 10) : 1 + random.below(3);
    for (std::uint64_t i = 0; i < count; ++i) {
      changed.push_back(static_cast<VertexIndex>(random.below(n)));
    }
    for (VertexIndex v : changed) {
      weight[v] = random_weight(random);
      incremental.set_entry_cost(v, weight[v]);
    }
    full.run_vertex_costs(graph, weight, graph.exits());
    const VertexIndex expected = full.best_successor_vertex_costs(graph, weight, current);
    const VertexIndex got = incremental.best_successor(current);
    EXPECT_EQ(got, expected) << "replan " << replan << " at vertex " << graph.vertex(current).id;
    if (got != expected) {
      return counts;
    }
    std::string problem = compare_vertex(graph, full, incremental, current);
    for (ArcIndex a : graph.out_arcs(current)) {
      if (problem.empty()) {
        problem = compare_vertex(graph, full, incremental, graph.arc(a).target);
      }
    }
    for (VertexIndex v = 0; check_all && problem.empty() && v < n; ++v) {
      problem = compare_vertex(graph, full, incremental, v);
    }
    EXPECT_EQ(problem, "") << "replan " << replan;
    if (!problem.empty()) {
      return counts;
    }
    ++counts.replans;
    if (expected == kNoVertex || graph.is_exit(expected) || random.below(50) == 0) {
      // A new mission: begin again lazily, go back to the checkpoint, or go on; sometimes the
      // state reached becomes the checkpoint.
      current = static_cast<VertexIndex>(random.below(n));
      const std::uint64_t how = random.below(3);
      if (how == 0) {
        incremental.reset(graph, weight, graph.exits());
        checkpoint_weight.clear();
      } else if (how == 1 && !checkpoint_weight.empty()) {
        incremental.restore();
        weight = checkpoint_weight;
        ++counts.restores;
      }
      if (random.below(3) == 0) {
        incremental.checkpoint();
        checkpoint_weight = weight;
      }
    } else {
      current = expected;
    }
  }
  return counts;
}

// A random graph of n vertices: a random tree plus `extra` random links (directed: arcs, so
// some vertices reach no exit), with a few exits.
Graph random_graph(std::uint64_t seed, std::uint32_t n, std::uint32_t extra, bool directed) {
  RandomStream random(seed, RandomPurpose::test, 7);
  GraphBuilder builder("random", directed);
  for (std::uint32_t v = 0; v < n; ++v) {
    Vertex vertex;
    vertex.id = std::to_string(v);
    vertex.exit = v == 0 || random.below(25) == 0;
    builder.add_vertex(std::move(vertex), "");
  }
  std::set<std::pair<std::uint64_t, std::uint64_t>> linked; // the builder refuses a link twice
  const auto link = [&](std::uint64_t a, std::uint64_t b) {
    if (a != b && linked.insert({a, b}).second && (directed || linked.insert({b, a}).second)) {
      builder.add_link(std::to_string(a), std::to_string(b), 1.0, "");
    }
  };
  for (std::uint32_t v = 1; v < n; ++v) {
    link(random.below(v), v);
  }
  for (std::uint32_t i = 0; i < extra; ++i) {
    const std::uint64_t a = random.below(n);
    link(a, random.below(n));
  }
  return std::move(builder).build();
}

TEST(IncrementalTargetSearch, AgreesWithTheFullSearchOnRandomGraphs) {
  std::uint64_t replans = 0;
  for (std::uint64_t g = 0; g < 24; ++g) {
    const auto n = static_cast<std::uint32_t>(10 + 20 * g);
    const Graph graph = random_graph(g, n, n / (1 + static_cast<std::uint32_t>(g % 3)), g % 2 == 1);
    replans += replay(graph, 100 + g, 1500, n <= 100).replans;
  }
  EXPECT_EQ(replans, 24u * 1500u);
}

TEST(IncrementalTargetSearch, AgreesWithTheFullSearchOnGrids) {
  std::uint64_t replans = 0;
  replans += replay(grid_map(GridSpec{8, 8, 1.0}), 1, 15000, true).replans;
  replans += replay(grid_map(GridSpec{1, 30, 1.0}), 2, 5000, true).replans;
  replans += replay(grid_map(GridSpec{30, 30, 1.0}), 3, 10000, false).replans;
  replans += replay(grid_map(GridSpec{40, 60, 1.0}), 4, 5000, false).replans;
  EXPECT_EQ(replans, 35000u);
}

TEST(IncrementalTargetSearch, AgreesWithTheFullSearchOnTheSchool) {
  if (!paths::locate_data()) {
    GTEST_SKIP() << "no data directory: run make setup";
  }
  const Graph school =
      load_scenario(std::filesystem::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "scenarios" / "iros22.toml",
                    PlannerRegistry::with_builtins())
          .graph;
  const ReplayCounts counts = replay(school, 5, 30000, true);
  EXPECT_EQ(counts.replans, 30000u);
  EXPECT_GT(counts.restores, 100u);
}

TEST(IncrementalTargetSearch, SettlesLazilyAndStartsOverOnReset) {
  const Graph graph = grid_map(GridSpec{1, 9, 1.0}); // a path 0 … 8 with exits at 0, 4 and 8
  std::vector<double> weight(9, 1.0);
  IncrementalTargetSearch search;
  search.reset(graph, weight, graph.exits());
  EXPECT_EQ(search.expansions(), 0u);
  EXPECT_EQ(search.cost(3), 1.0); // entering 4 costs 1
  EXPECT_EQ(search.target(3), 4u);
  const std::uint64_t settled = search.expansions();
  EXPECT_LT(settled, 9u); // vertex 6 is not needed for vertex 3
  search.set_entry_cost(4, 5.0);
  EXPECT_EQ(search.cost(3), 3.0); // now 2 → 1 → 0
  EXPECT_EQ(search.arcs(3), 3u);
  EXPECT_EQ(search.target(3), 0u);
  EXPECT_EQ(search.best_successor(3), 2u);
  search.set_entry_cost(4, 2.0); // 3 → 4 costs 2, 3 → 2 → 1 → 0 costs 3
  EXPECT_EQ(search.best_successor(3), 4u);
  search.reset(graph, weight, graph.exits());
  EXPECT_EQ(search.expansions(), 0u);
  EXPECT_EQ(search.cost(3), 1.0);
}

TEST(TargetSearch, TheTargetFollowsTheBestSuccessor) {
  // s reaches exit x (s → a → x: 0.5 + 1.5) and exit y (s → b → y: 1.5 + 0.5) equally cheaply.
  // The search finds y first (b is settled before a), but the best successor is a (the lower
  // index), so the target is x.
  const Graph graph = parse_node_link(
      R"({"directed": true, "nodes": [{"id": "s"}, {"id": "a"}, {"id": "b"}, {"id": "y", "exit": true},
          {"id": "x", "exit": true}],
          "links": [{"source": "s", "target": "a"}, {"source": "s", "target": "b"},
                    {"source": "a", "target": "x"}, {"source": "b", "target": "y"}]})",
      "two-exits.json");
  const std::vector<double> weight{1.0, 0.5, 1.5, 0.5, 1.5};
  TargetSearch full;
  full.run_vertex_costs(graph, weight, graph.exits());
  const VertexIndex s = *graph.find("s");
  EXPECT_EQ(full.best_successor_vertex_costs(graph, weight, s), *graph.find("a"));
  EXPECT_EQ(full.target(s), *graph.find("x"));
  IncrementalTargetSearch incremental;
  incremental.reset(graph, weight, graph.exits());
  EXPECT_EQ(incremental.target(s), *graph.find("x"));
}

// The fire grid with the risk-aware planner twice, searching in full and incrementally.
std::string fire_grid(const testing::SmallInputs& inputs) {
  const std::string modalities = R"(["no-sensor", "vision", "L-2", "VL-2", "full-knowledge", "oracle"])";
  return testing::fire_grid_scenario(inputs, fmt::format(R"(
[[planners]]
name = "risk-aware"
label = "full"
search = "full"
modalities = {}

[[planners]]
name = "risk-aware"
label = "incremental"
modalities = {}
)",
                                                         modalities, modalities));
}

// Every mission of the first half of the cells against the matching one of the second half:
// records, trace texts and every decision's candidates; counts the decisions compared.
void expect_full_and_incremental_missions_identical(const testing::SmallInputs& inputs, const std::string& scenario,
                                                    std::uint64_t& decisions) {
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(scenario), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  const std::size_t half = experiment.cells().size() / 2;
  ASSERT_GT(half, 0u);
  for (std::size_t cell = 0; cell < half; ++cell) {
    for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
      std::vector<TraceEntry> full_trace;
      std::vector<TraceEntry> incremental_trace;
      const MissionRecord full = replay_mission(experiment, registry, cell, run, &full_trace);
      const MissionRecord incremental = replay_mission(experiment, registry, half + cell, run, &incremental_trace);
      ASSERT_EQ(full, incremental) << "cell " << cell << ", run " << run;
      ASSERT_EQ(full_trace.size(), incremental_trace.size());
      for (std::size_t i = 0; i < full_trace.size(); ++i) {
        ASSERT_EQ(full_trace[i].detail, incremental_trace[i].detail) << "cell " << cell << ", run " << run;
        if (!full_trace[i].decision) {
          continue;
        }
        const DecisionExplanation& a = *full_trace[i].decision->explanation;
        const DecisionExplanation& b = *incremental_trace[i].decision->explanation;
        ASSERT_EQ(a.candidates.size(), b.candidates.size());
        for (std::size_t k = 0; k < a.candidates.size(); ++k) {
          EXPECT_EQ(a.candidates[k].vertex, b.candidates[k].vertex);
          EXPECT_EQ(a.candidates[k].entry_weight, b.candidates[k].entry_weight);
          EXPECT_EQ(a.candidates[k].cost_to_exit, b.candidates[k].cost_to_exit);
          EXPECT_EQ(a.candidates[k].arcs, b.candidates[k].arcs);
          EXPECT_EQ(a.candidates[k].exit, b.candidates[k].exit);
        }
        EXPECT_EQ(a.chosen, b.chosen);
        EXPECT_EQ(a.tie, b.tie);
        EXPECT_EQ(a.settled_by, b.settled_by);
        ++decisions;
      }
    }
  }
}

TEST(IncrementalTargetSearch, MissionsAreIdenticalWithTheFullSearch) {
  const testing::SmallInputs inputs;
  std::uint64_t decisions = 0;
  expect_full_and_incremental_missions_identical(inputs, fire_grid(inputs), decisions);
  EXPECT_GT(decisions, 10000u);
}

// Under an evolving hazard the beliefs change between decisions at vertices the team observes
// again (and everywhere under full-knowledge and the oracle): the incremental search repairs only
// those and still answers as the full one.
TEST(IncrementalTargetSearch, MissionsAreIdenticalWithTheFullSearchUnderAnEvolvingHazard) {
  const testing::SmallInputs inputs{testing::SmallInputs::kEveryLevel};
  std::uint64_t decisions = 0;
  expect_full_and_incremental_missions_identical(inputs, fire_grid(inputs) + testing::SmallInputs::kSpreadingHazard,
                                                 decisions);
  EXPECT_GT(decisions, 2000u); // fewer than under the static hazard: the fire kills sooner
}

// As in a sweep: one planner of each kind goes through every cell of a run before the next run,
// so τ and the modality change at every mission; the incremental planner keeps one search per τ
// and starts each mission by rolling it back to its checkpoint.
TEST(IncrementalTargetSearch, OnePlannerThroughEveryCellAgreesWithTheFullSearch) {
  const testing::SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(fire_grid(inputs)), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  const std::size_t half = experiment.cells().size() / 2;
  const auto planner_of = [&](std::size_t cell) {
    return make_planner(registry, experiment.scenario().planners[experiment.cells()[cell].planner]);
  };
  const std::unique_ptr<Planner> full = planner_of(0);
  const std::unique_ptr<Planner> incremental = planner_of(half);
  World world;
  MissionWorkspace workspace;
  std::uint64_t missions = 0;
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    sample_world(experiment, run, world);
    for (std::size_t cell = 0; cell < half; ++cell) {
      const MissionRecord expected = simulate_mission(experiment, cell, world, *full, workspace);
      ASSERT_EQ(simulate_mission(experiment, half + cell, world, *incremental, workspace), expected)
          << "cell " << cell << ", run " << run;
      ++missions;
    }
  }
  EXPECT_GT(missions, 1000u);
}

} // namespace
} // namespace hazsim
