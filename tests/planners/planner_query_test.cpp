// What a planner is told (planners/planner.hpp): the cell, the run, the sensing range, the prior,
// the arcs left and the observed mask, in every query and at the mission's start and end; and
// that nothing it is told depends on the true images, hence the true danger, of the vertices the
// team has not observed.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/mission_observation_simulator.hpp"
#include "hazsim/sensing/observation_model.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace hazsim {
namespace {

template <class T> void append_bytes(std::string& digest, std::span<const T> values) {
  digest.append(reinterpret_cast<const char*>(values.data()), values.size_bytes());
}

// Everything a query says, as bytes (the random stream by what it draws first, from a copy).
std::string query_digest(const PlanningQuery& query) {
  std::string digest = fmt::format("{} {} {} {} {} {} {} {} {} {} {}|", query.current, query.belief_revision, query.tau,
                                   query.step, query.all_changed, query.modality, query.run, query.sensing_range,
                                   query.arcs_left, query.beliefs.size(), query.graph.vertex_count());
  append_bytes(digest, query.beliefs);
  append_bytes(digest, query.survival);
  append_bytes(digest, query.observed);
  append_bytes(digest, query.changed);
  append_bytes(digest, query.exits);
  append_bytes(digest, std::span<const double>(query.prior));
  RandomStream random = query.random;
  digest += fmt::format("|{}", random.uniform());
  // What the observation simulator answers about the neighbours and a few fixed vertices.
  if (const ObservationSimulator* simulator = query.observations) {
    std::vector<VertexIndex> asked{0, 7, 50, 100, 143};
    for (ArcIndex a : query.graph.out_arcs(query.current)) asked.push_back(query.graph.arc(a).target);
    for (VertexIndex v : asked) {
      append_bytes(digest, simulator->pool(v));
      const std::uint32_t image = simulator->sample_image(v, random);
      const DangerPmf belief = simulator->observe(image, random);
      digest += fmt::format("|{} {} {} {}", image, simulator->sample_danger(image, random),
                            simulator->sample_image_from_prior(random), simulator->sample_image_of_level(3, random));
      append_bytes(digest, std::span<const double>(belief));
      append_bytes(digest, std::span<const double>(simulator->truth(image)));
    }
  } else {
    digest += "|no simulator";
  }
  return digest;
}

// A planner (the risk-aware one unless told), with every query, start and end written down.
class WatchingPlanner final : public Planner {
public:
  explicit WatchingPlanner(std::unique_ptr<Planner> inner = std::make_unique<RiskAwarePlanner>())
      : inner_(std::move(inner)) {}
  void begin_mission(const MissionStart& start) override {
    starts.push_back(start);
    modality = std::string(start.modality);
    inner_->begin_mission(start);
  }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    digests.push_back(query_digest(query));
    queries.push_back(Seen{query.step, query.arcs_left, query.run, std::string(query.modality), query.sensing_range,
                           query.prior, {query.observed.begin(), query.observed.end()},
                           {query.survival.begin(), query.survival.end()}});
    return inner_->next_vertex(query);
  }
  void end_mission(const MissionOutcome& outcome) override {
    ends.push_back(outcome);
    inner_->end_mission(outcome);
  }

  struct Seen {
    std::uint64_t step, arcs_left, run;
    std::string modality;
    std::uint32_t sensing_range;
    DangerPmf prior;
    std::vector<std::uint8_t> observed;
    std::vector<double> survival;
  };
  std::vector<MissionStart> starts;
  std::string modality;
  std::vector<Seen> queries;
  std::vector<std::string> digests;
  std::vector<MissionOutcome> ends;

private:
  std::unique_ptr<Planner> inner_;
};

class PlannerQuery : public ::testing::Test {
protected:
  testing::SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded = load_experiment(
      inputs.write_scenario("sensing_range = 2\nprior = [1, 2, 3, 2, 1]\n" + testing::fire_grid_scenario(inputs, R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "L-2", "VL-2", "full-knowledge", "oracle"]
)")),
      inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
};

TEST_F(PlannerQuery, TellsTheCellTheRunTheRangeThePriorAndTheArcsLeft) {
  World world;
  MissionWorkspace workspace;
  const DangerPmf prior = experiment.scenario().fusion.prior;
  EXPECT_NEAR(prior[2], 3.0 / 9.0, 1e-15); // the scenario's, normalised
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    const Modality& modality = experiment.cells()[cell].modality;
    for (std::uint64_t run = 0; run < 20; ++run) {
      sample_world(experiment, run, world);
      WatchingPlanner planner;
      const MissionRecord record = simulate_mission(experiment, cell, world, planner, workspace);
      ASSERT_EQ(planner.starts.size(), 1u);
      const MissionStart& start = planner.starts.front();
      EXPECT_EQ(planner.modality, modality.name());
      EXPECT_EQ(start.run, run);
      EXPECT_EQ(start.sensing_range, 2u);
      EXPECT_EQ(start.prior, prior);
      EXPECT_EQ(start.step_cap, experiment.scenario().step_cap);
      ASSERT_EQ(planner.queries.size(), record.replans);
      for (const WatchingPlanner::Seen& seen : planner.queries) {
        EXPECT_EQ(seen.modality, modality.name());
        EXPECT_EQ(seen.run, run);
        EXPECT_EQ(seen.sensing_range, 2u);
        EXPECT_EQ(seen.prior, prior);
        EXPECT_EQ(seen.arcs_left, experiment.scenario().step_cap - seen.step);
        ASSERT_EQ(seen.observed.size(), experiment.graph().vertex_count());
        for (VertexIndex v = 0; v < seen.observed.size(); ++v) {
          if (modality.knows_map()) {
            EXPECT_EQ(seen.observed[v], 1) << "vertex " << v;
          } else if (!seen.observed[v]) {
            // Not observed: believed to be the prior.
            EXPECT_EQ(seen.survival[v], survival_probability(prior, experiment.cells()[cell].tau)) << "vertex " << v;
          }
        }
      }
      ASSERT_EQ(planner.ends.size(), 1u);
      EXPECT_EQ(planner.ends.front().end, record.end);
      EXPECT_EQ(planner.ends.front().steps, record.steps);
      EXPECT_EQ(planner.ends.front().final_vertex, record.final_vertex);
    }
  }
}

// The world of run r with every vertex the team never observed nor entered in `seen` showing
// another image: other true PMFs, other dangers, the same everywhere the team looked.
World with_other_unseen_images(const Experiment& experiment, World world, const WatchingPlanner& seen,
                               const MissionRecord& record, std::size_t& changed) {
  const std::size_t n = world.images().size();
  std::vector<std::uint8_t> looked(n, 0);
  looked[world.start] = 1;
  looked[record.final_vertex] = 1;
  for (const WatchingPlanner::Seen& query : seen.queries) {
    for (std::size_t v = 0; v < n; ++v) looked[v] |= query.observed[v];
  }
  const std::uint32_t images = static_cast<std::uint32_t>(experiment.observations().image_count());
  changed = 0;
  for (VertexIndex v = 0; v < n; ++v) {
    if (!looked[v]) {
      world.set_image(v, (world.image(v) + 1) % images);
      ++changed;
    }
  }
  return world;
}

TEST_F(PlannerQuery, NothingDependsOnTheImagesOfVerticesNotObserved) {
  ASSERT_GT(experiment.observations().image_count(), 1u);
  World world;
  MissionWorkspace workspace;
  std::size_t compared = 0;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    if (experiment.cells()[cell].modality.knows_map()) {
      continue; // full-knowledge and the oracle are told every vertex's image by definition
    }
    for (std::uint64_t run = 0; run < 30; ++run) {
      sample_world(experiment, run, world);
      WatchingPlanner first;
      const MissionRecord record = simulate_mission(experiment, cell, world, first, workspace);
      std::size_t changed = 0;
      const World other = with_other_unseen_images(experiment, world, first, record, changed);
      WatchingPlanner second;
      EXPECT_EQ(simulate_mission(experiment, cell, other, second, workspace), record);
      ASSERT_EQ(second.digests, first.digests) << "cell " << cell << ", run " << run;
      compared += changed > 0 ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 100u); // missions that left vertices unseen, whose images were changed
}

// The same for every built-in planner, with the default parameters: those that sample worlds and
// simulate observations (hindsight, pomcp) draw them from the simulator, never from the run's
// images, so their choices, hence what they are told next, do not change either.
TEST_F(PlannerQuery, NoBuiltInPlannerDependsOnTheImagesOfVerticesNotObserved) {
  World world;
  MissionWorkspace workspace;
  for (const std::string& name : registry.names()) {
    if (name == "optimal") {
      continue; // this 144-vertex grid is far beyond an exact solver: tests/planners/optimal_planner_test.cpp
    }
    std::size_t compared = 0;
    for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
      if (experiment.cells()[cell].modality.knows_map()) {
        continue;
      }
      for (std::uint64_t run = 0; run < 8; ++run) {
        sample_world(experiment, run, world);
        WatchingPlanner first(registry.create(name, PlannerParameters{}));
        const MissionRecord record = simulate_mission(experiment, cell, world, first, workspace);
        std::size_t changed = 0;
        const World other = with_other_unseen_images(experiment, world, first, record, changed);
        WatchingPlanner second(registry.create(name, PlannerParameters{}));
        EXPECT_EQ(simulate_mission(experiment, cell, other, second, workspace), record) << name;
        ASSERT_EQ(second.digests, first.digests) << name << ", cell " << cell << ", run " << run;
        compared += changed > 0 ? 1 : 0;
      }
    }
    EXPECT_GT(compared, 20u) << name;
  }
}

// The digests are not blind: changing the image of a vertex the team observed, under vision,
// changes what the planner is told.
TEST_F(PlannerQuery, TheDigestSeesAnObservedImage) {
  World world;
  MissionWorkspace workspace;
  std::size_t vision = 0;
  while (experiment.cells()[vision].modality.name() != "vision") ++vision;
  std::size_t differing = 0;
  for (std::uint64_t run = 0; run < 30; ++run) {
    sample_world(experiment, run, world);
    WatchingPlanner first;
    simulate_mission(experiment, vision, world, first, workspace);
    World other = world;
    const std::vector<std::uint8_t>& observed = first.queries.front().observed;
    for (VertexIndex v = 0; v < observed.size(); ++v) {
      if (observed[v]) {
        other.set_image(v, (other.image(v) + 1) % static_cast<std::uint32_t>(experiment.observations().image_count()));
      }
    }
    WatchingPlanner second;
    simulate_mission(experiment, vision, other, second, workspace);
    differing += second.digests.front() != first.digests.front() ? 1 : 0;
  }
  EXPECT_GT(differing, 0u);
}

// The simulator draws as a run does: an image from the vertex's pool, and a vision observation of
// an image is what the mission's own observation of it gives.
TEST_F(PlannerQuery, TheSimulatorDrawsFromThePoolsAndObservesAsTheTeamDoes) {
  std::size_t vision = 0;
  while (experiment.cells()[vision].modality.name() != "vision") ++vision;
  const Modality& modality = experiment.cells()[vision].modality;
  const MissionObservationSimulator simulator(experiment, modality);
  RandomStream random(5, RandomPurpose::test);
  std::vector<std::uint32_t> scratch;
  for (VertexIndex v = 0; v < experiment.graph().vertex_count(); ++v) {
    const std::span<const std::uint32_t> pool = simulator.pool(v);
    const std::uint32_t image = simulator.sample_image(v, random);
    EXPECT_NE(std::find(pool.begin(), pool.end(), image), pool.end());
    RandomStream words_a(9, RandomPurpose::test, v);
    RandomStream words_b(9, RandomPurpose::test, v);
    EXPECT_EQ(simulator.observe(image, words_a), experiment.observations().observe(modality, image, words_b, scratch));
    const int danger = simulator.sample_danger(image, random);
    EXPECT_GE(danger, 1);
    EXPECT_LE(danger, 5);
  }
  // From the prior [1, 2, 3, 2, 1]/9: the small dataset's pool images have levels of their own;
  // every draw is a pool image.
  for (int i = 0; i < 100; ++i) {
    EXPECT_LT(simulator.sample_image_from_prior(random), simulator.image_count());
  }
}

} // namespace
} // namespace hazsim
