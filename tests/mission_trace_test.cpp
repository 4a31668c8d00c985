// The structured trace of a mission (engine/mission_trace.hpp): what each observation sensed,
// against the caches; the danger drawn on every entry, against the world; the beliefs and arc of
// every decision. Tracing changes no record.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace hazsim {
namespace {

using testing::SmallInputs;

void expect_pmf(const DangerPmf& pmf, const std::string& where) {
  EXPECT_NEAR(std::accumulate(pmf.begin(), pmf.end(), 0.0), 1.0, 1e-12) << where;
  for (double p : pmf) {
    EXPECT_GE(p, 0.0) << where;
  }
}

class MissionTraceTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::unique_ptr<LoadedExperiment> load(const std::string& text) {
    return load_experiment(inputs.write_scenario(text), inputs.files, registry);
  }
};

// Each observe entry lists the vertices newly observed with what the caches say of their images
// (the small vision cache's y_V, the words' ratings as their levels), each survival_check entry the
// danger of the world's draw, and each decision the whole belief and the arc walked next.
TEST_F(MissionTraceTest, EveryEventKeepsWhatTheTeamSensedAndMet) {
  const auto loaded = load(inputs.scenario_text());
  const Experiment& experiment = *loaded->experiment;
  const Graph& graph = experiment.graph();
  const auto& keywords = experiment.inputs().dataset->keywords();
  std::size_t observations = 0;
  std::size_t words = 0;
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const Cell& cell = experiment.cells()[c];
    for (std::uint64_t run : {0u, 5u, 11u, 23u}) {
      World world;
      sample_world(experiment, run, world);
      std::vector<TraceEntry> trace;
      const MissionRecord record = replay_mission(experiment, registry, c, run, &trace);
      const std::string where = fmt::format("{} run {}", experiment.cell_name(c), run);
      std::vector<std::uint32_t> visits(graph.vertex_count(), 0);
      const TraceDangerDraw* last_draw = nullptr;
      for (const TraceEntry& entry : trace) {
        EXPECT_TRUE(entry.observations.empty() || entry.event.kind == EventKind::observe) << where;
        EXPECT_EQ(entry.danger.has_value(), entry.event.kind == EventKind::survival_check) << where;
        EXPECT_EQ(entry.decision.has_value(), entry.event.kind == EventKind::replan && entry.detail != "step cap reached");
        for (const TraceObservation& observation : entry.observations) {
          ++observations;
          const PoolImage& image = experiment.observations().image(world.image[observation.vertex]);
          EXPECT_EQ(observation.sensed.vision,
                    cell.modality.uses_vision() ? testing::kSmallVisionPredictions[image.dataset_index] : 0)
              << where;
          const std::uint32_t said = cell.modality.uses_language() ? static_cast<std::uint32_t>(cell.modality.words) : 0;
          EXPECT_EQ(observation.sensed.words.size(),
                    std::min(said, experiment.observations().word_count(world.image[observation.vertex])))
              << where;
          for (const auto& [keyword, level] : observation.sensed.words) {
            ++words;
            EXPECT_EQ(keywords[keyword].image, image.dataset_index) << where << ": a word about the vertex's image";
            EXPECT_EQ(level, keywords[keyword].rating) << where << ": the small cache predicts the rating";
          }
          expect_pmf(observation.belief, where);
          EXPECT_EQ(observation.survival, survival_probability(observation.belief, cell.tau)) << where;
          if (cell.modality.name() == "no-sensor") {
            EXPECT_EQ(observation.belief, experiment.observations().initial_belief(cell.modality, 0)) << where;
          }
        }
        if (entry.danger) {
          const TraceDangerDraw& danger = *entry.danger;
          EXPECT_EQ(danger.visit, visits[entry.event.vertex]++) << where;
          EXPECT_EQ(danger.level, danger_on_entry(experiment, world, entry.event.vertex, danger.visit)) << where;
          EXPECT_EQ(danger.survived, danger.level <= cell.tau) << where;
          EXPECT_EQ(danger.image, world.image[entry.event.vertex]) << where;
          last_draw = &danger;
        }
        if (entry.decision) {
          const TraceDecision& decision = *entry.decision;
          ASSERT_EQ(decision.beliefs.size(), graph.vertex_count()) << where;
          for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
            EXPECT_EQ(decision.survival[v], survival_probability(decision.beliefs[v], cell.tau)) << where;
          }
          ASSERT_TRUE(decision.arc.has_value()) << where; // the built-ins never strand on this map
          EXPECT_EQ(graph.arc(*decision.arc).source, entry.event.vertex) << where;
          EXPECT_EQ(graph.arc(*decision.arc).target, decision.chosen) << where;
        }
      }
      if (record.steps > 0) {
        ASSERT_NE(last_draw, nullptr) << where;
        EXPECT_EQ(last_draw->survived, record.end != MissionEnd::hazard) << where;
      }
    }
  }
  EXPECT_GT(observations, 100u);
  EXPECT_GT(words, 20u);
}

// The sweep passes no trace; a traced replay must be the same mission, record for record.
TEST_F(MissionTraceTest, TracingChangesNoRecord) {
  const auto loaded = load(testing::fire_grid_scenario(inputs, R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "VL-2"]
)"));
  const Experiment& experiment = *loaded->experiment;
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    for (std::uint64_t run = 0; run < 40; ++run) {
      std::vector<TraceEntry> trace;
      EXPECT_EQ(replay_mission(experiment, registry, c, run, &trace), replay_mission(experiment, registry, c, run))
          << experiment.cell_name(c) << " run " << run;
    }
  }
}

} // namespace
} // namespace hazsim
