// The hindsight planner on a case checked by hand, and on the fire grid beside the risk-aware one.

#include "hazsim/planners/hindsight_planner.hpp"

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/map/map_io.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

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
  const DangerPmf& truth(std::uint32_t image) const override { return truths_[image]; }
  int sample_danger(std::uint32_t, RandomStream&) const override { return 1; }
  DangerPmf observe(std::uint32_t image, RandomStream&) const override { return truths_[image]; }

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
  const auto ask = [&](Planner& planner, const ObservationSimulator* observations) {
    RandomStream random(1, RandomPurpose::test);
    const PlanningQuery query{graph, 0, beliefs, survival, 1, 2, graph.exits(), 0, random, {}, true,
                              observed, "vision", 0, 1, prior, 10, observations};
    return planner.next_vertex(query);
  };
  HindsightPlanner hindsight(64, UnknownImages::pools, 1e-6);
  RiskAwarePlanner risk_aware;
  // By hand: through "good" every world survives with 0.9; through "mixed" with 1.0 or 0.2, a mean
  // near 0.6. The risk-aware planner sees 0.4 both ways and takes the lower index.
  EXPECT_EQ(ask(hindsight, &simulator), 2u);
  EXPECT_EQ(ask(risk_aware, &simulator), 1u);
  // Without a simulator there is nothing to sample: the risk-aware choice.
  EXPECT_EQ(ask(hindsight, nullptr), 1u);
}

TEST(HindsightPlanner, ToldEveryImageItChoosesAsTheRiskAwarePlanner) {
  const testing::SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(testing::fire_grid_scenario(inputs, R"(
[[planners]]
name = "risk-aware"
modalities = ["vision", "oracle"]

[[planners]]
name = "hindsight"
samples = 4
modalities = ["vision", "oracle"]
)")),
                                      inputs.files, registry, 60);
  EXPECT_EQ(testing::expect_second_planner_as_first(*loaded->experiment, registry, "oracle"), 3u); // one per τ
}

} // namespace
} // namespace hazsim
