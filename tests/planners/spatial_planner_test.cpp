// The spatial planner on a case checked by hand; at coupling 0 it is the risk-aware planner, and
// hindsight on spatial beliefs at coupling 0 is hindsight on the prior, mission for mission.

#include "hazsim/planners/spatial_planner.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hazsim {
namespace {

// s = 0 reaches the exit e = 3 through a = 1 or b = 2, neither observed; f = 4, next to a only,
// was seen burning (level 5 for sure). s and e are observed but told nothing (the prior).
TEST(SpatialPlanner, TurnsAwayFromTheWayNextToAnObservedHazard) {
  const Graph graph = parse_node_link(
      R"({"directed": false, "nodes": [{"id": "s"}, {"id": "a"}, {"id": "b"}, {"id": "e", "exit": true}, {"id": "f"}],
          "links": [{"source": "s", "target": "a"}, {"source": "a", "target": "e"}, {"source": "s", "target": "b"},
                    {"source": "b", "target": "e"}, {"source": "a", "target": "f"}]})",
      "next-to-fire.json");
  const DangerPmf uniform{0.2, 0.2, 0.2, 0.2, 0.2};
  const std::vector<DangerPmf> beliefs{uniform, uniform, uniform, uniform, {0, 0, 0, 0, 1}};
  const std::vector<double> survival{0.4, 0.4, 0.4, 0.4, 0.0};
  const std::vector<std::uint8_t> observed{1, 0, 0, 1, 1};
  RandomStream random(1, RandomPurpose::test);
  const PlanningQuery query{graph, 0, beliefs, survival, 1, 2, graph.exits(), 0, random, {}, true,
                            observed, "vision", 0, 1, uniform, 10, nullptr};
  const auto ask = [&](Planner& planner) {
    planner.begin_mission(MissionStart{graph, 0, 2, graph.exits()});
    return planner.next_vertex(query);
  };
  // By hand, λ = 0.5: the prior-believed s and e tell their neighbours nothing (Σ_a 0.2 ψ(a, d) = 1);
  // f tells a P(d_a) = 0.5 [d_a = 5] + 0.5 · 0.2, so ŝ_a = P(d_a ≤ 2) = 0.1 + 0.1 = 0.2 at τ = 2,
  // against ŝ_b = 0.4: through b. The risk-aware planner sees 0.4 both ways and takes a, the lower index.
  SpatialPlanner spatial(SpatialBeliefSettings{0.5}, 1e-6);
  RiskAwarePlanner risk_aware;
  EXPECT_EQ(ask(spatial), 2u);
  EXPECT_EQ(ask(risk_aware), 1u);
  SpatialPlanner uncoupled(SpatialBeliefSettings{0.0}, 1e-6);
  EXPECT_EQ(ask(uncoupled), 1u);
  EXPECT_EQ(ask(spatial), 2u); // a second mission: the same answer
  const auto explanation = spatial.explain(query);
  ASSERT_TRUE(explanation);
  ASSERT_EQ(explanation->candidates.size(), 2u);
  EXPECT_NEAR(explanation->candidates[0].entry_weight, -std::log(0.2), 1e-9);
  EXPECT_NEAR(explanation->candidates[1].entry_weight, -std::log(0.4), 1e-9);
}

// Two planners of one fire-grid experiment give the same record in every run of every cell.
void expect_same_missions(const std::string& planners, std::size_t expected_cells) {
  const testing::SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(testing::fire_grid_scenario(inputs, planners)),
                                      inputs.files, registry, {.runs = 40});
  EXPECT_EQ(testing::expect_second_planner_as_first(*loaded->experiment, registry), expected_cells);
}

TEST(SpatialPlanner, WithoutCouplingItIsTheRiskAwarePlanner) {
  expect_same_missions(R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "VL-3"]

[[planners]]
name = "spatial"
coupling = 0.0
modalities = ["no-sensor", "vision", "VL-3"]
)",
                       9);
}

TEST(SpatialPlanner, HindsightOnUncoupledSpatialBeliefsIsHindsightOnThePrior) {
  expect_same_missions(R"(
[[planners]]
name = "hindsight"
samples = 3
modalities = ["vision", "VL-3"]

[[planners]]
label = "hindsight-spatial"
name = "hindsight"
samples = 3
beliefs = "spatial"
coupling = 0.0
modalities = ["vision", "VL-3"]
)",
                       6);
}

TEST(SpatialPlanner, SpatialBeliefsWithPoolsAreRefusedNamingTheKey) {
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  PlannerParameters given;
  given.set("beliefs", std::string("spatial"));
  given.set("unknown", std::string("pools"));
  try {
    registry.create("hindsight", registry.resolve("hindsight", given));
    FAIL() << "no error";
  } catch (const PlannerParameterError& error) {
    EXPECT_EQ(error.key(), "beliefs");
  }
}

} // namespace
} // namespace hazsim
