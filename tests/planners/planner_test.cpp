// Planners on hand-made graphs with known safest paths; the multi-target search; the registry.

#include "hazsim/map/map_formats.hpp"
#include "hazsim/map/path_search.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/planners/shortest_path_planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

// A ladder with two routes from s to the exit x and a longer third one:
//   s — a — b — x        (3 arcs)
//   s — c — x            (2 arcs)
//   s — d — e — f — x    (4 arcs)
Graph ladder() {
  return parse_node_link(R"({"nodes": [{"id": "s"}, {"id": "a"}, {"id": "b"}, {"id": "c"}, {"id": "d"},
      {"id": "e"}, {"id": "f"}, {"id": "x", "exit": true}],
      "links": [{"source": "s", "target": "a"}, {"source": "a", "target": "b"}, {"source": "b", "target": "x"},
                {"source": "s", "target": "c"}, {"source": "c", "target": "x"},
                {"source": "s", "target": "d", "length": 0.1}, {"source": "d", "target": "e", "length": 0.1},
                {"source": "e", "target": "f", "length": 0.1}, {"source": "f", "target": "x", "length": 0.1}]})",
                         "ladder.json");
}

struct Beliefs {
  explicit Beliefs(const Graph& graph) : survival(graph.vertex_count(), 1.0), belief(graph.vertex_count()) {}
  void set(const Graph& graph, const char* id, double s) { survival[*graph.find(id)] = s; }
  std::vector<double> survival;
  std::vector<DangerPmf> belief;
};

VertexIndex ask(Planner& planner, const Graph& graph, const Beliefs& beliefs, const char* at, std::uint64_t revision = 1) {
  RandomStream random(1, RandomPurpose::planner);
  planner.begin_mission(MissionStart{graph, *graph.find(at), 3, graph.exits()});
  const PlanningQuery query{graph, *graph.find(at), beliefs.belief, beliefs.survival, revision, 3, graph.exits(), 0, random};
  return planner.next_vertex(query);
}

std::string id(const Graph& graph, VertexIndex v) { return v == kNoVertex ? "none" : graph.vertex(v).id; }

TEST(RiskAware, TakesTheSafestPathNotTheShortest) {
  const Graph graph = ladder();
  Beliefs beliefs(graph);
  // Route via c: 0.5 · 1 = 0.5. Route via a, b: 0.9 · 0.9 · 1 = 0.81. Route via d…f: 0.6⁴ ≈ 0.13.
  beliefs.set(graph, "c", 0.5);
  beliefs.set(graph, "a", 0.9);
  beliefs.set(graph, "b", 0.9);
  for (const char* v : {"d", "e", "f"}) {
    beliefs.set(graph, v, 0.6);
  }
  beliefs.set(graph, "x", 0.6);
  RiskAwarePlanner planner;
  EXPECT_EQ(id(graph, ask(planner, graph, beliefs, "s")), "a");
  // Make a–b worse than c: 0.7 · 0.7 = 0.49 < 0.5.
  beliefs.set(graph, "a", 0.7);
  beliefs.set(graph, "b", 0.7);
  EXPECT_EQ(id(graph, ask(planner, graph, beliefs, "s", 2)), "c");
}

TEST(RiskAware, CostToGoIsMinusLogOfTheBestPathSurvival) {
  const Graph graph = ladder();
  Beliefs beliefs(graph);
  beliefs.set(graph, "a", 0.9);
  beliefs.set(graph, "b", 0.8);
  beliefs.set(graph, "c", 0.5);
  beliefs.set(graph, "x", 0.95);
  for (const char* v : {"d", "e", "f"}) {
    beliefs.set(graph, v, 0.5);
  }
  std::vector<double> cost(graph.vertex_count());
  const RiskAwarePlanner planner;
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    cost[v] = planner.weight(beliefs.survival[v]);
  }
  TargetSearch search;
  search.run_vertex_costs(graph, cost, graph.exits());
  EXPECT_NEAR(search.cost(*graph.find("s")), -std::log(0.9 * 0.8 * 0.95), 1e-12);
  EXPECT_EQ(search.arcs(*graph.find("s")), 3u);
  EXPECT_EQ(search.cost(*graph.find("x")), 0.0);
}

TEST(RiskAware, EqualRisksGoToTheFewestArcsThenTheLowerIndex) {
  const Graph graph = ladder();
  const Beliefs beliefs(graph); // ŝ = 1 everywhere: every path costs 0 (τ = 5)
  RiskAwarePlanner planner;
  EXPECT_EQ(id(graph, ask(planner, graph, beliefs, "s")), "c"); // 2 arcs beat 3 and 4
  // From a: a → b → x (2 arcs) beats a → s → c → x (3 arcs).
  EXPECT_EQ(id(graph, ask(planner, graph, beliefs, "a")), "b");
  // A tie in cost and arcs: the square s — p — x, s — q — x goes to the lower index (p).
  const Graph square = parse_node_link(R"({"nodes": [{"id": "s"}, {"id": "q"}, {"id": "p"}, {"id": "x", "exit": true}],
      "links": [{"source": "s", "target": "q"}, {"source": "q", "target": "x"}, {"source": "s", "target": "p"},
                {"source": "p", "target": "x"}]})",
                                       "square.json");
  const Beliefs flat(square);
  EXPECT_EQ(id(square, ask(planner, square, flat, "s")), "q"); // q was written first: index 1 < 2
}

TEST(RiskAware, ClampsAtEpsilonSoThatOneDeadlyVertexBeatsTwo) {
  const Graph graph = ladder();
  Beliefs beliefs(graph);
  for (const char* v : {"a", "b", "c"}) {
    beliefs.set(graph, v, 0.0); // certainly deadly
  }
  RiskAwarePlanner planner(1e-6);
  EXPECT_DOUBLE_EQ(planner.weight(0.0), -std::log(1e-6));
  EXPECT_EQ(id(graph, ask(planner, graph, beliefs, "s")), "d"); // no deadly vertex on d–e–f
  for (const char* v : {"d", "e", "f"}) {
    beliefs.set(graph, v, 0.0);
  }
  EXPECT_EQ(id(graph, ask(planner, graph, beliefs, "s", 2)), "c"); // one deadly vertex rather than two or three
  EXPECT_THROW(RiskAwarePlanner(0.0), std::invalid_argument);
}

// Fuzz finding (scenario_toml): a fused PMF summing to 1 + 1 ulp gave ŝ > 1 at τ = 5, a weight
// −log ŝ < 0, and the search around a cycle of such vertices never settled.
TEST(RiskAware, SurvivalAboveOneWeighsNothingAndTheSearchEnds) {
  const Graph graph = ladder();
  Beliefs beliefs(graph);
  const double above_one = std::nextafter(1.0, 2.0);
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    beliefs.set(graph, graph.vertex(v).id.c_str(), above_one);
  }
  RiskAwarePlanner planner;
  EXPECT_EQ(planner.weight(above_one), 0.0);
  EXPECT_NE(ask(planner, graph, beliefs, "s"), kNoVertex);
}

TEST(RiskAware, RecomputesWhenTheBeliefRevisionChanges) {
  const Graph graph = ladder();
  Beliefs beliefs(graph);
  RiskAwarePlanner planner;
  RandomStream random(1, RandomPurpose::planner);
  const VertexIndex s = *graph.find("s");
  planner.begin_mission(MissionStart{graph, s, 3, graph.exits()});
  const PlanningQuery first{graph, s, beliefs.belief, beliefs.survival, 1, 3, graph.exits(), 0, random};
  EXPECT_EQ(id(graph, planner.next_vertex(first)), "c");
  beliefs.set(graph, "c", 0.01);
  const PlanningQuery changed{graph, s, beliefs.belief, beliefs.survival, 2, 3, graph.exits(), 1, random};
  EXPECT_EQ(id(graph, planner.next_vertex(changed)), "a");
}

TEST(RiskAware, SeesNoWayOutOfAComponentWithoutExit) {
  const Graph graph = parse_node_link(R"({"nodes": [{"id": "s"}, {"id": "t"}, {"id": "x", "exit": true}, {"id": "y"}],
      "links": [{"source": "s", "target": "t"}, {"source": "x", "target": "y"}]})",
                                      "split.json");
  const Beliefs beliefs(graph);
  RiskAwarePlanner planner;
  EXPECT_EQ(ask(planner, graph, beliefs, "s"), kNoVertex);
}

TEST(ShortestPath, IgnoresDangerAndCountsHopsOrLength) {
  const Graph graph = ladder();
  Beliefs beliefs(graph);
  beliefs.set(graph, "c", 0.0);
  ShortestPathPlanner hops(PathMetric::hops);
  EXPECT_EQ(id(graph, ask(hops, graph, beliefs, "s")), "c");
  ShortestPathPlanner length(PathMetric::length); // d–e–f–x is 0.4 long; the others have no geometry: 1 per arc
  EXPECT_EQ(id(graph, ask(length, graph, beliefs, "s")), "d");
}

TEST(Registry, MakesBuiltinsAndChecksParameters) {
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"forecast", "hindsight", "optimal", "pomcp", "risk-aware", "shortest-path", "spatial"}));
  PlannerParameters parameters;
  parameters.set("epsilon", 1e-3);
  EXPECT_TRUE(registry.create("risk-aware", parameters));
  parameters.set("epsilon", 2.0);
  try {
    registry.create("risk-aware", parameters);
    FAIL();
  } catch (const PlannerParameterError& error) {
    EXPECT_EQ(error.key(), "epsilon");
    EXPECT_THAT(error.what(), HasSubstr("(0, 1)"));
  }
  PlannerParameters typo;
  typo.set("epsilonn", 1e-3);
  try {
    registry.create("risk-aware", typo);
    FAIL();
  } catch (const PlannerParameterError& error) {
    EXPECT_EQ(error.key(), "epsilonn");
    EXPECT_THAT(error.what(), HasSubstr("unknown parameter of planner 'risk-aware'"));
  }
  PlannerParameters metric;
  metric.set("metric", std::string("miles"));
  EXPECT_THROW(registry.create("shortest-path", metric), PlannerParameterError);
  metric.set("metric", std::int64_t{3});
  EXPECT_THROW(registry.create("shortest-path", metric), PlannerParameterError);
}

TEST(Registry, RefusesDuplicateNamesAndBadDeclarations) {
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto make = [](const PlannerParameters&) { return std::make_unique<RiskAwarePlanner>(); };
  EXPECT_THROW(registry.add("risk-aware", "again", {}, make), std::invalid_argument);
  EXPECT_THROW(registry.add("twice", "x", {ParameterSpec::flag("a", true, ""), ParameterSpec::flag("a", false, "")}, make),
               std::invalid_argument);
  EXPECT_THROW(registry.add("bad-default", "x", {ParameterSpec::integer("n", -1, "").at_least(0)}, make),
               std::invalid_argument);
  registry.add("mine", "a test planner", {}, make);
  EXPECT_TRUE(registry.contains("mine"));
  EXPECT_EQ(registry.info("mine").description, "a test planner");
}

TEST(Registry, ResolvesDefaultsWithoutMakingAPlanner) {
  int made = 0;
  PlannerRegistry registry;
  registry.add("counted", "counts its constructions",
               {ParameterSpec::number("rate", 0.5, "a rate").at_least(0).at_most(1),
                ParameterSpec::integer("depth", 3, "a depth").at_least(1),
                ParameterSpec::text("mode", "fast", {"fast", "slow"}, "a mode"), ParameterSpec::flag("on", false, "")},
               [&made](const PlannerParameters&) {
                 ++made;
                 return std::make_unique<RiskAwarePlanner>();
               });
  PlannerParameters given;
  given.set("rate", std::int64_t{1}); // a TOML integer is a number too
  const PlannerParameters resolved = registry.resolve("counted", given);
  EXPECT_EQ(made, 0);
  EXPECT_EQ(resolved.number("rate"), 1.0);
  EXPECT_EQ(resolved.integer("depth"), 3);
  EXPECT_EQ(resolved.text("mode"), "fast");
  EXPECT_FALSE(resolved.flag("on"));
  EXPECT_EQ(resolved.as_text().at("rate"), "1");
  given.set("depth", 2.5);
  EXPECT_THROW(registry.resolve("counted", given), PlannerParameterError);
  given.set("depth", std::int64_t{0});
  try {
    registry.resolve("counted", given);
    FAIL();
  } catch (const PlannerParameterError& error) {
    EXPECT_EQ(error.key(), "depth");
    EXPECT_THAT(error.what(), HasSubstr("must lie in 1.., not 0"));
  }
}

TEST(Registry, DescribesRanges) {
  EXPECT_EQ(ParameterSpec::number("e", 0.5, "").greater_than(0).less_than(1).range_text(), "(0, 1)");
  EXPECT_EQ(ParameterSpec::number("e", 0.5, "").at_least(0).range_text(), "[0, ∞)");
  EXPECT_EQ(ParameterSpec::integer("n", 0, "").at_least(0).at_most(1000).range_text(), "0..1000");
  EXPECT_EQ(ParameterSpec::text("m", "a", {"a", "b"}, "").range_text(), "\"a\" or \"b\"");
  EXPECT_EQ(ParameterSpec::flag("f", true, "").range_text(), "true or false");
}

} // namespace
} // namespace hazsim
