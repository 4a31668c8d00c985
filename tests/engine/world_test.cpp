// A run's world draws a vertex's image when it is first asked for, and a mission starts from the
// workspace the last one left, resetting only what that one touched: neither may change a draw or
// an answer.
#include "hazsim/engine/world.hpp"

#include "hazsim/core/rng.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace hazsim {
namespace {

using testing::fire_grid_scenario;
using testing::SmallInputs;

constexpr const char* kPlanners = R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "VL-2", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor", "vision"]
)";

class WorldTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded =
      load_experiment(inputs.write_scenario(fire_grid_scenario(inputs, kPlanners)), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
};

TEST_F(WorldTest, ImagesDrawnOnDemandAreTheImagesDrawnAllAtOnce) {
  const Scenario& scenario = experiment.scenario();
  const std::size_t n = experiment.graph().vertex_count();
  for (std::uint64_t run = 0; run < 20; ++run) {
    World eager;
    World lazy;
    sample_world(experiment, run, eager);
    sample_world(experiment, run, lazy);
    const std::span<const std::uint32_t> all = eager.images();
    ASSERT_EQ(all.size(), n);
    for (VertexIndex v = static_cast<VertexIndex>(n); v-- > 0;) { // the other order
      EXPECT_EQ(lazy.image(v), all[v]) << "run " << run << ", vertex " << v;
      const auto pool = experiment.pool(scenario.segment_of_vertex[v]);
      const std::uint32_t defined =
          pool.size() == 1 ? pool.front()
                           : pool[RandomStream(scenario.seed, RandomPurpose::image_choice, run, v).below(pool.size())];
      EXPECT_EQ(all[v], defined) << "the image is the (run, vertex) stream's draw from the segment's pool";
    }
    const std::span<const std::uint32_t> again = lazy.images();
    EXPECT_TRUE(std::equal(again.begin(), again.end(), all.begin(), all.end()));
  }
}

TEST_F(WorldTest, AWorkspaceReusedAcrossCellsAndRunsGivesTheMissionsOfFreshOnes) {
  std::vector<std::unique_ptr<Planner>> planners;
  for (const PlannerSpec& spec : experiment.scenario().planners) {
    planners.push_back(make_planner(registry, spec));
  }
  MissionWorkspace reused;
  World world;
  std::size_t missions = 0;
  for (std::uint64_t run = 0; run < 25; ++run) {
    sample_world(experiment, run, world);
    for (std::size_t c = 0; c < experiment.cells().size(); ++c) { // cells of other τ and modalities in turn
      Planner& planner = *planners[experiment.cells()[c].planner];
      const MissionRecord record = simulate_mission(experiment, c, world, planner, reused);
      MissionWorkspace fresh;
      const std::unique_ptr<Planner> fresh_planner = make_planner(registry, experiment.scenario().planners[experiment.cells()[c].planner]);
      EXPECT_EQ(simulate_mission(experiment, c, world, *fresh_planner, fresh), record) << "run " << run << ", cell " << c;
      EXPECT_EQ(reused.belief, fresh.belief) << "run " << run << ", cell " << c;
      EXPECT_EQ(reused.survival, fresh.survival);
      EXPECT_EQ(reused.observed, fresh.observed);
      EXPECT_EQ(reused.observed_at, fresh.observed_at);
      EXPECT_EQ(reused.visits, fresh.visits);
      ++missions;
    }
  }
  EXPECT_GT(missions, 100u);
}

TEST_F(WorldTest, DrawsSharedByTheCellsOfARunAreTheStreamsOwn) {
  const Scenario& scenario = experiment.scenario();
  const ObservationModel& model = experiment.observations();
  World world;
  std::vector<std::uint32_t> direct;
  for (std::uint64_t run = 0; run < 20; ++run) {
    sample_world(experiment, run, world);
    for (VertexIndex v = 0; v < experiment.graph().vertex_count(); ++v) {
      const std::uint32_t image = world.image(v);
      for (std::uint64_t visit = 0; visit < 3; ++visit) { // a first visit's draw is kept; the others are not
        EXPECT_EQ(world.danger_on_entry(v, visit, image), danger_on_entry(experiment, run, v, visit, image));
      }
      const std::uint32_t available = model.word_count(image);
      for (std::uint32_t k : {2u, 1u, std::min(available, 7u)}) { // fewer, then more, than the cells hear
        if (k > available) continue;
        RandomStream words(scenario.seed, RandomPurpose::word_sampling, run, v);
        sample_without_replacement(words, available, k, direct);
        const std::span<const std::uint32_t> said = world.words_said(v, k);
        ASSERT_GE(said.size(), k);
        EXPECT_TRUE(std::equal(direct.begin(), direct.end(), said.begin())) << "run " << run << ", vertex " << v;
      }
    }
  }
}

} // namespace
} // namespace hazsim
