// The pomcp planner on cases checked by hand, its determinism and tree reuse on the fire grid, and
// its fallback to the risk-aware choice.

#include "hazsim/planners/pomcp_planner.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/mission_observation_simulator.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace hazsim {
namespace {

// Two images: 0 deadly at τ = 2 (all mass on level 5, survival 0), 1 safe (level 1, survival 1).
// Each vertex has a pool of its own; from the prior, either image with probability 1/2. Observing
// an image tells its truth.
class TwoImagesSimulator final : public ObservationSimulator {
public:
  explicit TwoImagesSimulator(std::vector<std::vector<std::uint32_t>> pools) : pools_(std::move(pools)) {}
  std::uint32_t image_count() const override { return 2; }
  std::span<const std::uint32_t> pool(VertexIndex v) const override { return pools_[v]; }
  std::uint32_t sample_image(VertexIndex v, RandomStream& random) const override {
    return pools_[v][random.below(pools_[v].size())];
  }
  std::uint32_t sample_image_from_prior(RandomStream& random) const override {
    return static_cast<std::uint32_t>(random.below(2));
  }
  std::uint32_t sample_image_of_level(int level, RandomStream&) const override { return level == 5 ? 0 : 1; }
  const DangerPmf& truth(std::uint32_t image) const override { return truths_[image]; }
  int sample_danger(std::uint32_t image, RandomStream&) const override { return image == 0 ? 5 : 1; }
  DangerPmf observe(std::uint32_t image, RandomStream&) const override { return truths_[image]; }
  std::vector<BeliefOutcome> outcomes(std::uint32_t image) const override { return {{truths_[image], 1.0}}; }
  std::vector<BeliefOutcome> belief_model_outcomes(int) const override { return {{DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2}, 1.0}}; }

private:
  std::vector<std::vector<std::uint32_t>> pools_;
  std::vector<DangerPmf> truths_{{0, 0, 0, 0, 1}, {1, 0, 0, 0, 0}};
};

constexpr DangerPmf kPrior{0.2, 0.2, 0.2, 0.2, 0.2}; // ŝ = 0.4 at τ = 2

// A query at vertex 0 of `graph` with τ = 2, sensing range 1 and 20 arcs left.
VertexIndex ask(Planner& planner, const Graph& graph, const std::vector<double>& survival,
                const std::vector<std::uint8_t>& observed, const ObservationSimulator* observations) {
  const std::vector<DangerPmf> beliefs(survival.size(), kPrior); // only ŝ matters here
  RandomStream random(1, RandomPurpose::test);
  const PlanningQuery query{graph, 0, beliefs, survival, 1, 2, graph.exits(), 0, random, {}, true,
                            observed, "vision", 0, 1, kPrior, 20, observations};
  return planner.next_vertex(query);
}

PomcpPlanner::Settings settings(std::int64_t simulations, UnknownImages unknown) {
  PomcpPlanner::Settings settings;
  settings.simulations = simulations;
  settings.unknown = unknown;
  return settings;
}

// s = 0 reaches the exit e = 3 through a = 1 (not observed: believed as the prior, ŝ = 0.4; its pool
// holds only the deadly image) or through b = 2 (observed, a known moderate risk: ŝ = 0.3).
TEST(PomcpPlanner, AvoidsAnUnobservedVertexWhosePoolIsDeadly) {
  const Graph graph = parse_node_link(
      R"({"directed": true, "nodes": [{"id": "s"}, {"id": "a"}, {"id": "b"}, {"id": "e", "exit": true}],
          "links": [{"source": "s", "target": "a"}, {"source": "a", "target": "e"},
                    {"source": "s", "target": "b"}, {"source": "b", "target": "e"}]})",
      "two-routes.json");
  const std::vector<double> survival{1.0, 0.4, 0.3, 1.0};
  const std::vector<std::uint8_t> observed{1, 0, 1, 1};
  const TwoImagesSimulator simulator({{1}, {0}, {1}, {1}});
  // By hand. Through b every simulation is worth ŝ_b · ŝ_e = 0.3 · 1 = 0.3. Through a, with the
  // pools, every particle shows a the deadly image: survival 0, worth 0, so b. From the prior, a
  // shows either image with probability 1/2: worth 0 or 1, a mean near 0.5 > 0.3, so a — as the
  // risk-aware planner, which compares the prior's 0.4 with 0.3. (b beats the risk-aware choice a by
  // 0.3 with no noise at all: every value through either is the same, so `confidence` keeps b.)
  PomcpPlanner pools(settings(256, UnknownImages::pools));
  EXPECT_EQ(ask(pools, graph, survival, observed, &simulator), 2u);
  const auto& root = pools.tree().node(0).actions;
  ASSERT_EQ(root.size(), 2u);
  EXPECT_EQ(root[0].mean(), 0.0);
  EXPECT_NEAR(root[1].mean(), 0.3, 1e-12);
  PomcpPlanner prior(settings(256, UnknownImages::prior));
  EXPECT_EQ(ask(prior, graph, survival, observed, &simulator), 1u);
  EXPECT_NEAR(prior.tree().node(0).actions[0].mean(), 0.5, 0.1);
  RiskAwarePlanner risk_aware;
  EXPECT_EQ(ask(risk_aware, graph, survival, observed, &simulator), 1u);
  // Without a simulator there is nothing to sample: the risk-aware choice.
  EXPECT_EQ(ask(pools, graph, survival, observed, nullptr), 1u);
  EXPECT_TRUE(pools.tree().empty());
}

// s = 0 goes through m = 1 (known safe), from where the team sees x = 3 and y = 4 (each deadly or
// safe with probability 1/2, independently) and takes one to the exit e = 5; or through k = 2 (a
// known ŝ_k = 0.6) straight to e.
struct LookFirst {
  Graph graph = parse_node_link(
      R"({"directed": true, "nodes": [{"id": "s"}, {"id": "m"}, {"id": "k"}, {"id": "x"}, {"id": "y"},
                                       {"id": "e", "exit": true}],
          "links": [{"source": "s", "target": "m"}, {"source": "m", "target": "x"}, {"source": "m", "target": "y"},
                    {"source": "x", "target": "e"}, {"source": "y", "target": "e"},
                    {"source": "s", "target": "k"}, {"source": "k", "target": "e"}]})",
      "look-first.json");
  std::vector<double> survival{1.0, 1.0, 0.6, 0.4, 0.4, 1.0};
  std::vector<std::uint8_t> observed{1, 1, 1, 0, 0, 1};
  TwoImagesSimulator simulator{{{1}, {1}, {1}, {0, 1}, {0, 1}, {1}}};
  VertexIndex ask(Planner& planner) const { return hazsim::ask(planner, graph, survival, observed, &simulator); }
};

TEST(PomcpPlanner, GoesWhereItWillSeeWhichWayIsSafe) {
  const LookFirst case_;
  // By hand. The risk-aware planner scores m by 1 · 0.4 · 1 = 0.4 < 0.6 and goes through k. But on
  // arriving at m the team sees x and y; unless both are deadly (probability 1/4) it takes a safe
  // one: m is worth 3/4 = 0.75 > 0.6. The tree learns it below m, one node per observation key,
  // the estimate a little under 0.75 (UCT still tries the deadly side now and then). Its standard
  // error is about √(0.19 / 4000) ≈ 0.007, so m beats the risk-aware choice k by far more than the
  // default 2 standard errors; asked for 100, pomcp keeps k.
  PomcpPlanner pomcp(settings(4000, UnknownImages::pools));
  EXPECT_EQ(case_.ask(pomcp), 1u);
  const auto& root = pomcp.tree().node(0).actions;
  ASSERT_EQ(root.size(), 2u);
  EXPECT_NEAR(root[0].mean(), 0.75, 0.05);
  EXPECT_NEAR(root[1].mean(), 0.6, 1e-12);
  EXPECT_EQ(root[0].children.size(), 4u); // (x, y) deadly or not
  RiskAwarePlanner risk_aware;
  EXPECT_EQ(case_.ask(risk_aware), 2u);
  PomcpPlanner::Settings cautious = settings(4000, UnknownImages::pools);
  cautious.confidence = 100;
  PomcpPlanner unconvinced(cautious);
  EXPECT_EQ(case_.ask(unconvinced), 2u);
}

TEST(PomcpPlanner, StopsGrowingAtItsNodeCap) {
  const LookFirst case_;
  PomcpPlanner::Settings capped = settings(500, UnknownImages::pools);
  capped.max_nodes = 3;
  PomcpPlanner pomcp(capped);
  const VertexIndex next = case_.ask(pomcp);
  EXPECT_TRUE(next == 1u || next == 2u);
  EXPECT_EQ(pomcp.tree().size(), 3u);
  const auto& root = pomcp.tree().node(0).actions;
  EXPECT_EQ(root[0].visits + root[1].visits, 500u); // every simulation still counted
}

// The fire grid with pomcp (default parameters but fewer simulations) and risk-aware cells.
class PomcpOnTheFireGrid : public ::testing::Test {
protected:
  testing::SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded = load_experiment(
      inputs.write_scenario("sensing_range = 2\n" + testing::fire_grid_scenario(inputs, R"(
[[planners]]
name = "risk-aware"
modalities = ["vision", "VL-2", "oracle"]

[[planners]]
name = "pomcp"
simulations = 64
modalities = ["vision", "VL-2", "oracle"]
)")),
      inputs.files, registry, {.runs = 30});
  const Experiment& experiment = *loaded->experiment;
  std::size_t half = experiment.cells().size() / 2; // the pomcp cells follow the risk-aware ones
};

TEST_F(PomcpOnTheFireGrid, TheSameQueriesGiveTheSameChoicesAndRecords) {
  const PlannerSpec& spec = experiment.scenario().planners[1];
  const std::unique_ptr<Planner> reused = make_planner(registry, spec); // one instance for every mission
  World world;
  MissionWorkspace workspace;
  std::size_t differing_from_risk_aware = 0;
  for (std::size_t cell = half; cell < experiment.cells().size(); ++cell) {
    for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
      const MissionRecord first = replay_mission(experiment, registry, cell, run);
      EXPECT_EQ(replay_mission(experiment, registry, cell, run), first) << "cell " << cell << ", run " << run;
      sample_world(experiment, run, world);
      EXPECT_EQ(simulate_mission(experiment, cell, world, *reused, workspace), first)
          << "cell " << cell << ", run " << run << ": an instance that planned other missions";
      differing_from_risk_aware += first != replay_mission(experiment, registry, cell - half, run) ? 1 : 0;
    }
  }
  EXPECT_GT(differing_from_risk_aware, 0u); // it does plan otherwise
}

TEST_F(PomcpOnTheFireGrid, ToldEveryImageItChoosesAsTheRiskAwarePlanner) {
  EXPECT_EQ(testing::expect_second_planner_as_first(experiment, registry, "oracle"), 3u); // one per τ
}

// Forwards to a pomcp planner and notes how many nodes each decision carried over.
class KeptNodes final : public Planner {
public:
  explicit KeptNodes(PomcpPlanner::Settings settings) : inner(settings) {}
  void begin_mission(const MissionStart& start) override { inner.begin_mission(start); }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    const VertexIndex next = inner.next_vertex(query);
    kept.push_back(inner.kept_nodes());
    return next;
  }
  PomcpPlanner inner;
  std::vector<std::size_t> kept;
};

TEST_F(PomcpOnTheFireGrid, CarriesTheSubtreeOfTheRealStepOver) {
  std::size_t vision = half;
  while (experiment.cells()[vision].modality.name() != "vision") ++vision;
  World world;
  MissionWorkspace workspace;
  std::size_t decisions = 0;
  std::size_t reusing = 0;
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    sample_world(experiment, run, world);
    KeptNodes planner(settings(256, UnknownImages::prior));
    const MissionRecord record = simulate_mission(experiment, vision, world, planner, workspace);
    ASSERT_EQ(planner.kept.size(), record.replans);
    EXPECT_EQ(planner.kept.front(), 0u); // a mission starts afresh
    decisions += planner.kept.size() - 1;
    reusing += static_cast<std::size_t>(std::count_if(planner.kept.begin() + 1, planner.kept.end(),
                                                      [](std::size_t kept) { return kept > 0; }));
  }
  EXPECT_GT(reusing, decisions / 2) << reusing << " of " << decisions << " later decisions kept a subtree";
}

// A replay has no simulator; a caller may have no observed mask: nothing to sample either way.
TEST_F(PomcpOnTheFireGrid, WithoutASimulatorOrAnObservedMaskItChoosesAsTheRiskAwarePlanner) {
  const Graph& graph = experiment.graph();
  const MissionObservationSimulator simulator(experiment, experiment.cells()[half].modality);
  PomcpPlanner pomcp(settings(64, UnknownImages::pools));
  RiskAwarePlanner risk_aware;
  RandomStream beliefs_random(4, RandomPurpose::test);
  std::vector<DangerPmf> beliefs(graph.vertex_count());
  std::vector<double> survival(graph.vertex_count());
  const std::vector<std::uint8_t> observed(graph.vertex_count(), 0);
  for (int trial = 0; trial < 20; ++trial) {
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      survival[v] = beliefs_random.uniform();
    }
    for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
      const MissionStart start{graph, at, 2, graph.exits()};
      pomcp.begin_mission(start);
      risk_aware.begin_mission(start);
      RandomStream random(1, RandomPurpose::planner, trial, at);
      const PlanningQuery replay{graph, at, beliefs, survival, 1, 2, graph.exits(), 0, random, {}, true, observed};
      const VertexIndex expected = risk_aware.next_vertex(replay);
      EXPECT_EQ(pomcp.next_vertex(replay), expected) << "trial " << trial << ", vertex " << at;
      const PlanningQuery unmasked{graph, at, beliefs, survival, 1, 2, graph.exits(), 0, random, {}, true, {},
                                   "vision", 0, 2, kPrior, 100, &simulator};
      EXPECT_EQ(pomcp.next_vertex(unmasked), expected) << "trial " << trial << ", vertex " << at;
    }
  }
}

} // namespace
} // namespace hazsim
