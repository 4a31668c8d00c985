// The hindsight planner on a case checked by hand, and on the fire grid beside the risk-aware one.

#include "hazsim/planners/hindsight_planner.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hazsim {
namespace {

// Three images: 0 is safe at τ = 2 with probability 0.9, 1 with 1.0, 2 with 0.2. Vertex 1 may show
// image 1 or 2 (a mean of 0.6), vertex 2 only image 0 (0.9).
class TwoPoolsSimulator final : public ObservationSimulator {
public:
  std::uint32_t image_count() const override { return 3; }
  std::span<const std::uint32_t> pool(VertexIndex v) const override {
    return v == 1 ? std::span<const std::uint32_t>(mixed_) : std::span<const std::uint32_t>(good_);
  }
  std::uint32_t sample_image(VertexIndex v, RandomStream& random) const override {
    const auto images = pool(v);
    return images[random.below(images.size())];
  }
  std::uint32_t sample_image_from_prior(RandomStream& random) const override {
    return static_cast<std::uint32_t>(random.below(3));
  }
  std::uint32_t sample_image_of_level(int level, RandomStream&) const override { return level <= 2 ? 1 : 2; }
  const DangerPmf& truth(std::uint32_t image) const override { return truths_[image]; }
  int sample_danger(std::uint32_t, RandomStream&) const override { return 1; }
  DangerPmf observe(std::uint32_t image, RandomStream&) const override { return truths_[image]; }
  std::vector<BeliefOutcome> outcomes(std::uint32_t image) const override { return {{truths_[image], 1.0}}; }
  std::vector<BeliefOutcome> belief_model_outcomes(int) const override { return {{DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2}, 1.0}}; }

private:
  std::vector<std::uint32_t> mixed_{1, 2};
  std::vector<std::uint32_t> good_{0};
  std::vector<DangerPmf> truths_{{0.5, 0.4, 0.1, 0, 0}, {1, 0, 0, 0, 0}, {0.1, 0.1, 0.8, 0, 0}};
};

// s = 0 reaches the exit e = 3 through 1 or through 2, neither observed, both believed as the prior.
TEST(HindsightPlanner, PrefersTheNeighbourWhosePoolIsSaferWhereBeliefsTie) {
  const Graph graph = parse_node_link(
      R"({"directed": false, "nodes": [{"id": "s"}, {"id": "mixed"}, {"id": "good"}, {"id": "e", "exit": true}],
          "links": [{"source": "s", "target": "mixed"}, {"source": "mixed", "target": "e"},
                    {"source": "s", "target": "good"}, {"source": "good", "target": "e"}]})",
      "two-ways.json");
  const DangerPmf prior{0.2, 0.2, 0.2, 0.2, 0.2};
  const std::vector<DangerPmf> beliefs{prior, prior, prior, {1, 0, 0, 0, 0}};
  const std::vector<double> survival{0.4, 0.4, 0.4, 1.0};
  const std::vector<std::uint8_t> observed{1, 0, 0, 1};
  const TwoPoolsSimulator simulator;
  const auto ask_seeing = [&](Planner& planner, const ObservationSimulator* observations,
                              std::span<const std::uint8_t> seen) {
    RandomStream random(1, RandomPurpose::test);
    const PlanningQuery query{graph, 0, beliefs, survival, 1, 2, graph.exits(), 0, random, {}, true,
                              seen, "vision", 0, 1, prior, 10, observations};
    return planner.next_vertex(query);
  };
  const auto ask = [&](Planner& planner, const ObservationSimulator* observations) {
    return ask_seeing(planner, observations, observed);
  };
  HindsightPlanner hindsight(64, UnknownImages::pools, 1e-6);
  RiskAwarePlanner risk_aware;
  const auto metrics = [&] {
    std::vector<double> values(2, -1.0);
    hindsight.report_metrics(values);
    return values;
  };
  // By hand: through "good" every world survives with 0.9; through "mixed" with 1.0 or 0.2, a mean
  // near 0.6. The risk-aware planner sees 0.4 both ways and takes the lower index.
  EXPECT_EQ(ask(hindsight, &simulator), 2u);
  EXPECT_EQ(ask(risk_aware, &simulator), 1u);
  // One decision (two neighbours reach the exit), contested: in the worlds where "mixed" shows
  // image 1 its way out survives with 1.0, better than 0.9.
  EXPECT_EQ(metrics(), (std::vector<double>{1, 1}));
  // Without a simulator there is one world: the risk-aware choice between equals, which no world
  // contests (the other way out is not strictly better).
  EXPECT_EQ(ask(hindsight, nullptr), 1u);
  EXPECT_EQ(metrics(), (std::vector<double>{2, 1}));
  hindsight.begin_mission(MissionStart{graph, 0, 2, graph.exits()});
  EXPECT_EQ(metrics(), (std::vector<double>{0, 0})) << "each mission counts afresh";
  // Every vertex observed: all 64 worlds are the team's, so they agree; a decision, not contested.
  EXPECT_EQ(ask_seeing(hindsight, &simulator, std::vector<std::uint8_t>{1, 1, 1, 1}), 1u);
  EXPECT_EQ(metrics(), (std::vector<double>{1, 0}));
}

// Missions on the fire grid (sim_fixtures.hpp).
class HindsightOnTheFireGrid : public ::testing::Test {
protected:
  const testing::SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::unique_ptr<LoadedExperiment> load(const std::string& planners, std::uint64_t runs) const {
    return load_experiment(inputs.write_scenario(testing::fire_grid_scenario(inputs, planners)), inputs.files,
                           registry, {.runs = runs});
  }
};

// The metrics of a sweep's mission: decisions are replans with a choice, contested ones among them.
TEST_F(HindsightOnTheFireGrid, ItsMetricsCountTheMissionsDecisions) {
  const auto loaded = load("[[planners]]\nname = \"hindsight\"\nunknown = \"pools\"\nmodalities = [\"vision\"]\n", 30);
  const Experiment& experiment = *loaded->experiment;
  double decisions = 0, contested = 0;
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    std::vector<double> metrics;
    const MissionRecord record = replay_mission(experiment, registry, 0, run, nullptr, &metrics);
    ASSERT_EQ(metrics.size(), 2u);
    EXPECT_LE(metrics[0], record.replans);
    EXPECT_LE(metrics[1], metrics[0]);
    EXPECT_EQ(metrics[0], std::floor(metrics[0]));
    decisions += metrics[0];
    contested += metrics[1];
  }
  EXPECT_GT(decisions, 0.0); // the grid has choices
  EXPECT_LT(contested, decisions);
}

TEST_F(HindsightOnTheFireGrid, ToldEveryImageItChoosesAsTheRiskAwarePlanner) {
  const auto loaded = load(R"(
[[planners]]
name = "risk-aware"
modalities = ["vision", "oracle"]

[[planners]]
name = "hindsight"
samples = 4
modalities = ["vision", "oracle"]
)", 60);
  EXPECT_EQ(testing::expect_second_planner_as_first(*loaded->experiment, registry, "oracle"), 3u); // one per τ
}

} // namespace
} // namespace hazsim
