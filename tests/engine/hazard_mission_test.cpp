// Missions under an evolving hazard (docs/semantics.md §3.7): the run's hazard timeline against
// `hazsim hazard`'s computation, the images a vertex shows as its level changes, and what the team
// meets — the danger on entry from the image shown at that moment, observations that follow the
// changes, knowledge modalities that know the building as it is — each re-derived here from the
// timeline alone.

#include "hazsim/engine/event_queue.hpp"
#include "hazsim/engine/hazard_run.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

// Each test under both evolving models (the parameter: the [hazard] table).
class HazardMissionTest : public ::testing::TestWithParam<const char*> {
protected:
  SmallInputs inputs{SmallInputs::kEveryLevel};
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> loaded = load_experiment(
      inputs.write_scenario(inputs.scenario_text(SmallInputs::kPlanners, GetParam())), inputs.files, registry, {.runs = 60});
  const Experiment& experiment = *loaded->experiment;

  std::uint32_t segment_named(const std::string& name) const {
    const auto& segments = experiment.scenario().segments;
    return static_cast<std::uint32_t>(
        std::find_if(segments.begin(), segments.end(), [&](const SegmentSpec& s) { return s.name == name; }) -
        segments.begin());
  }
  std::vector<std::string> image_paths(std::span<const std::uint32_t> pool) const {
    std::vector<std::string> paths;
    for (std::uint32_t image : pool) {
      paths.push_back(loaded->dataset.images()[experiment.observations().image(image).dataset_index].img_path);
    }
    return paths;
  }
};

// What the timeline says vertex v shows at time t: its last change at or before t (a change at t
// comes before the team's events at t), else its image at the start.
std::uint32_t image_at(const World& world, VertexIndex v, double t) {
  std::uint32_t image = world.image(v);
  for (const HazardChange& change : world.hazard.changes) {
    if (change.time > t) {
      break;
    }
    image = change.vertex == v ? change.image : image;
  }
  return image;
}

std::uint32_t version_at(const World& world, VertexIndex v, double t) {
  std::uint32_t version = 0;
  for (const HazardChange& change : world.hazard.changes) {
    if (change.time <= t && change.vertex == v) {
      version = change.version;
    }
  }
  return version;
}

TEST_P(HazardMissionTest, AVertexShowsItsSegmentsImagesOfItsLevelElseAnyTestImageOfIt) {
  const std::uint32_t calm = segment_named("calm");
  const std::uint32_t fire = segment_named("fire");
  using ::testing::ElementsAre;
  EXPECT_THAT(image_paths(experiment.level_pool(calm, 1)), ElementsAre("test/calm/img0.png", "test/calm/img1.png"));
  EXPECT_THAT(image_paths(experiment.level_pool(fire, 5)), ElementsAre("test/fire/img2.png", "test/fire/img3.png"));
  // Levels the segment's scenes lack: every test image of that level, whichever scene.
  EXPECT_THAT(image_paths(experiment.level_pool(calm, 3)), ElementsAre("test/smoke/img6.png"));
  EXPECT_THAT(image_paths(experiment.level_pool(calm, 5)), ElementsAre("test/fire/img2.png", "test/fire/img3.png"));
  EXPECT_THAT(image_paths(experiment.level_pool(fire, 1)), ElementsAre("test/calm/img0.png", "test/calm/img1.png"));
  EXPECT_THAT(image_paths(experiment.level_pool(fire, 4)), ElementsAre("test/smoke/img7.png"));
  // The longest arc (s–d, 3 m) walked step_cap = 4·|V| = 20 times at 1 m/s.
  EXPECT_DOUBLE_EQ(experiment.hazard_horizon(), 60.0);
}

TEST(HazardExperiment, ADatasetWithoutATestImageOfSomeLevelIsRefusedNamingIt) {
  const SmallInputs inputs; // test images of levels 1 and 5 only
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  try {
    load_experiment(inputs.write_scenario(inputs.scenario_text(SmallInputs::kPlanners, SmallInputs::kSpreadingHazard)),
                    inputs.files, registry);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), ::testing::ContainsRegex("small\\.toml: line [0-9]+ \\(hazard\\.model\\): no test image of"));
    EXPECT_THAT(error.what(), HasSubstr("has ground truth 2, so a vertex whose hazard reaches level 2 could show no image"));
  }
}

// The timeline of every run is the trajectory `hazsim hazard` prints, level change for level
// change, and each change shows an image of the new level from the vertex's level pool.
TEST_P(HazardMissionTest, EveryRunsTimelineIsItsHazardRunWithAnImageOfEachNewLevel) {
  const Scenario& scenario = experiment.scenario();
  std::size_t changes = 0;
  for (std::uint64_t run = 0; run < 60; ++run) {
    World world;
    sample_world(experiment, run, world);
    // hazsim hazard runs the scenario under the static model; the small scenario sets no `initial`,
    // so its start images are the world's.
    const HazardRun expected = simulate_hazard_run(experiment, scenario.hazard, run, experiment.hazard_horizon(), 1u << 20);
    std::map<VertexIndex, std::vector<std::pair<double, int>>> from_timeline;
    std::map<VertexIndex, std::uint32_t> versions;
    double previous = 0;
    for (std::size_t k = 0; k < world.hazard.groups(); ++k) {
      EXPECT_GT(world.hazard.group_time(k), previous);
      previous = world.hazard.group_time(k);
      for (const HazardChange& change : world.hazard.group(k)) {
        EXPECT_EQ(change.time, world.hazard.group_time(k));
        from_timeline[change.vertex].emplace_back(change.time, change.level);
        EXPECT_EQ(change.version, ++versions[change.vertex]);
        const PoolImage& image = experiment.observations().image(change.image);
        EXPECT_EQ(image.mode, change.level) << "run " << run;
        const auto pool = experiment.level_pool(scenario.segment_of_vertex[change.vertex], change.level);
        EXPECT_TRUE(std::find(pool.begin(), pool.end(), change.image) != pool.end());
        ++changes;
      }
    }
    for (VertexIndex v = 0; v < experiment.graph().vertex_count(); ++v) {
      const std::vector<std::pair<double, int>> after_start(expected.changes[v].begin() + 1, expected.changes[v].end());
      EXPECT_EQ(from_timeline[v], after_start) << "run " << run << ", vertex " << v;
      EXPECT_EQ(experiment.observations().image(world.image(v)).mode, expected.changes[v].front().second);
    }
  }
  EXPECT_GT(changes, 60u * 2); // the hazard changes in every run
}

// A segment's `initial` level that the drawn image does not show: the vertex shows an image of that
// level from the start.
TEST(HazardExperiment, AnInitialLevelGivesTheVertexAnImageOfThatLevelFromTheStart) {
  const SmallInputs inputs{SmallInputs::kEveryLevel};
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(
      inputs.write_scenario(inputs.scenario_text(SmallInputs::kPlanners, std::string(SmallInputs::kSpreadingHazard) +
                                                                             "\n[[hazard.segments]]\nsegment = "
                                                                             "\"calm\"\ninitial = 3\n")),
      inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  for (std::uint64_t run = 0; run < 10; ++run) {
    World world;
    sample_world(experiment, run, world);
    for (VertexIndex v = 0; v < experiment.graph().vertex_count(); ++v) {
      const bool calm = experiment.scenario().segments[experiment.scenario().segment_of_vertex[v]].name == "calm";
      EXPECT_EQ(experiment.observations().image(world.image(v)).mode, calm ? 3 : 5) << "run " << run << ", vertex " << v;
    }
  }
}

TEST(HazardEvents, AHazardChangeComesBeforeTheTeamsEventsAtTheSameInstant) {
  EventQueue queue;
  queue.schedule(1.0, EventKind::arrive, 2, 4);
  queue.schedule(0.5, EventKind::observe, 1);
  queue.schedule_hazard(1.0, 3);
  queue.schedule(1.0, EventKind::survival_check, 2);
  EXPECT_EQ(queue.next().kind, EventKind::observe);
  const Event hazard = queue.next();
  EXPECT_EQ(hazard.kind, EventKind::hazard);
  EXPECT_EQ(hazard.group, 3u);
  EXPECT_EQ(hazard.vertex, kNoVertex);
  EXPECT_EQ(queue.next().kind, EventKind::arrive); // then the team's, in the order they were scheduled
  EXPECT_EQ(queue.next().kind, EventKind::survival_check);
}

// Every entry meets the danger of the image the vertex shows at that moment: D = F⁻¹(u) with the
// entry's own u (per-transition world), F the CDF of that image's votes.
TEST_P(HazardMissionTest, TheDangerMetOnEntryIsThatOfTheImageShownThen) {
  std::size_t entries = 0, changed_entries = 0;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    for (std::uint64_t run = 0; run < 60; ++run) {
      World world;
      sample_world(experiment, run, world);
      std::vector<TraceEntry> trace;
      replay_mission(experiment, registry, cell, run, &trace);
      for (const TraceEntry& entry : trace) {
        if (!entry.danger) {
          continue;
        }
        const VertexIndex v = entry.event.vertex;
        const std::uint32_t image = image_at(world, v, entry.event.time);
        EXPECT_EQ(entry.danger->image, image) << experiment.cell_name(cell) << " run " << run;
        const double u = RandomStream(experiment.scenario().seed, RandomPurpose::survival, run, v, entry.danger->visit)
                             .uniform();
        int danger = 1;
        double cdf = 0;
        for (int d = 1; d < kDangerLevels; ++d) {
          cdf += experiment.observations().image(image).truth[static_cast<std::size_t>(d - 1)];
          danger += u >= cdf ? 1 : 0;
        }
        EXPECT_EQ(entry.danger->level, danger);
        ++entries;
        changed_entries += image != world.image(v) ? 1 : 0;
      }
    }
  }
  EXPECT_GT(changed_entries, entries / 10); // many entries meet a vertex that has changed since the start
}

// The team observes, on each arrival, every out-neighbour it has never observed or that has changed
// since it last did (and no other); what it senses is the observation of the image shown now, with
// the words of the vertex's current version.
// On the 12 × 12 fire grid, where missions are long enough to come back within range of a vertex.
TEST_P(HazardMissionTest, AVertexThatChangedSinceItWasObservedIsObservedAgain) {
  const auto grid = load_experiment(
      inputs.write_scenario(testing::fire_grid_scenario(inputs, SmallInputs::kPlanners) + GetParam(), "grid.toml"),
      inputs.files, registry, {.runs = 60});
  const Experiment& on_grid = *grid->experiment;
  const std::size_t cell = on_grid.require_cell("risk-aware", "VL-2", 4);
  const Modality& modality = on_grid.cells()[cell].modality;
  std::size_t again = 0;
  for (std::uint64_t run = 0; run < 60; ++run) {
    World world;
    sample_world(on_grid, run, world);
    std::vector<TraceEntry> trace;
    replay_mission(on_grid, registry, cell, run, &trace);
    std::map<VertexIndex, std::uint32_t> seen; // the version observed last
    for (const TraceEntry& entry : trace) {
      if (entry.event.kind != EventKind::observe) {
        continue;
      }
      const double t = entry.event.time;
      std::vector<VertexIndex> expected;
      for (const ArcIndex a : on_grid.graph().out_arcs(entry.event.vertex)) {
        const VertexIndex w = on_grid.graph().arc(a).target;
        const auto found = seen.find(w);
        if (found == seen.end() || found->second != version_at(world, w, t)) {
          expected.push_back(w);
          again += found == seen.end() ? 0 : 1;
        }
      }
      std::vector<VertexIndex> observed;
      for (const TraceObservation& observation : entry.observations) {
        observed.push_back(observation.vertex);
        const std::uint32_t version = version_at(world, observation.vertex, t);
        seen[observation.vertex] = version;
        RandomStream words = version == 0
                                 ? RandomStream(on_grid.scenario().seed, RandomPurpose::word_sampling, run, observation.vertex)
                                 : RandomStream(on_grid.scenario().seed, RandomPurpose::hazard_words, run,
                                                observation.vertex, version);
        std::vector<std::uint32_t> scratch;
        EXPECT_EQ(observation.belief,
                  on_grid.observations().observe(modality, image_at(world, observation.vertex, t), words, scratch));
      }
      EXPECT_EQ(observed, expected) << "run " << run << " at t = " << t;
    }
  }
  EXPECT_GT(again, 10u);
}

// full-knowledge and the oracle know the building as it is at each decision.
TEST_P(HazardMissionTest, KnowledgeModalitiesKnowEachVertexAsItIsNow) {
  for (const char* modality : {"full-knowledge", "oracle"}) {
    const std::size_t cell = experiment.require_cell("risk-aware", modality, 4);
    for (std::uint64_t run = 0; run < 30; ++run) {
      World world;
      sample_world(experiment, run, world);
      std::vector<TraceEntry> trace;
      replay_mission(experiment, registry, cell, run, &trace);
      for (const TraceEntry& entry : trace) {
        if (!entry.decision) {
          continue;
        }
        for (VertexIndex v = 0; v < experiment.graph().vertex_count(); ++v) {
          const DangerPmf expected =
              experiment.observations().initial_belief(experiment.cells()[cell].modality,
                                                       image_at(world, v, entry.event.time));
          EXPECT_EQ(entry.decision->beliefs[v], expected) << modality << " run " << run << ", vertex " << v;
        }
      }
    }
  }
}

TEST_P(HazardMissionTest, TheTraceShowsEachChangeAsAHazardEvent) {
  const std::size_t cell = experiment.require_cell("risk-aware", "vision", 4);
  std::vector<TraceEntry> trace;
  replay_mission(experiment, registry, cell, 0, &trace);
  const auto hazard = std::find_if(trace.begin(), trace.end(),
                                   [](const TraceEntry& e) { return e.event.kind == EventKind::hazard; });
  ASSERT_NE(hazard, trace.end());
  World world;
  sample_world(experiment, 0, world);
  EXPECT_EQ(hazard->event.time, world.hazard.group_time(0));
  EXPECT_THAT(hazard->detail, ::testing::StartsWith("now level "));
  EXPECT_THAT(format_trace(experiment, trace), ::testing::ContainsRegex("hazard +- +now level"));
}

INSTANTIATE_TEST_SUITE_P(Models, HazardMissionTest,
                         ::testing::Values(SmallInputs::kSpreadingHazard, SmallInputs::kIgnitionHazard),
                         [](const ::testing::TestParamInfo<const char*>& model) {
                           return model.index == 0 ? std::string("LinearSpread") : std::string("IgnitionSpread");
                         });

} // namespace
} // namespace hazsim
