// The structured trace of a mission (engine/mission_trace.hpp) and its JSON (results/
// mission_trace_json.hpp): what each observation sensed, against the caches; the danger drawn on
// every entry, against the world; the beliefs and arc of every decision; and the JSON keys that
// carry them, checked against the trace's other keys. Tracing changes no record.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/results/mission_trace_json.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <numeric>
#include <regex>
#include <set>

namespace hazsim {
namespace {

using nlohmann::json;
using testing::SmallInputs;

bool knows_map(const std::string& modality) { return modality == "full-knowledge" || modality == "oracle"; }

void expect_pmf(const DangerPmf& pmf, const std::string& where) {
  EXPECT_NEAR(std::accumulate(pmf.begin(), pmf.end(), 0.0), 1.0, 1e-12) << where;
  for (double p : pmf) {
    EXPECT_GE(p, 0.0) << where;
  }
}

// Everything the structured keys of a `hazsim run --json` document say, checked against its other
// keys (record, path, vertices, survival and observed flags) only.
void expect_structured_json(const json& document) {
  const int tau = document["tau"];
  const std::string where = fmt::format("{} τ={} run {}", document["modality"].get<std::string>(), tau,
                                        document["run"].get<int>());
  std::map<std::string, std::size_t> index;
  for (std::size_t v = 0; v < document["vertices"].size(); ++v) {
    index[document["vertices"][v]["id"].get<std::string>()] = v;
  }
  const std::size_t n = index.size();
  std::vector<int> before(n, knows_map(document["modality"].get<std::string>()) ? 1 : 0);
  const json& decisions = document["decisions"];
  for (std::size_t k = 0; k < decisions.size(); ++k) {
    const json& decision = decisions[k];
    const std::string at = where + fmt::format(" decision {}", k);
    const auto beliefs = decision["beliefs"].get<std::vector<DangerPmf>>();
    const auto survival = decision["survival"].get<std::vector<double>>();
    const auto observed = decision["observed"].get<std::vector<int>>();
    ASSERT_EQ(beliefs.size(), n) << at;
    for (std::size_t v = 0; v < n; ++v) {
      expect_pmf(beliefs[v], at);
      EXPECT_EQ(survival_probability(beliefs[v], tau), survival[v]) << at << " vertex " << v;
    }
    // The arc leads from the decision's vertex to the chosen one, the path's next vertex.
    if (decision["chosen"].is_null()) {
      EXPECT_TRUE(decision["arc"].is_null()) << at;
    } else {
      EXPECT_EQ(decision["arc"]["source"], decision["vertex"]) << at;
      EXPECT_EQ(decision["arc"]["target"], decision["chosen"]) << at;
      EXPECT_EQ(decision["arc"]["target"], document["path"][k + 1]) << at;
      EXPECT_GT(decision["arc"]["length"].get<double>(), 0.0) << at;
    }
    // The observations are exactly the vertices whose flag turns 1 here, with their ŝ from now on.
    std::set<std::size_t> turned;
    for (std::size_t v = 0; v < n; ++v) {
      if (observed[v] && !before[v]) {
        turned.insert(v);
      }
    }
    std::set<std::size_t> listed;
    for (const json& observation : decision["observations"]) {
      const std::size_t v = index.at(observation["vertex"].get<std::string>());
      listed.insert(v);
      EXPECT_EQ(observation["belief"].get<DangerPmf>(), beliefs[v]) << at;
      EXPECT_EQ(observation["survival"].get<double>(), survival[v]) << at;
    }
    EXPECT_EQ(listed, turned) << at;
    EXPECT_EQ(listed.size(), decision["observations"].size()) << at << ": a vertex is listed once";
    before = observed;
    // The danger drawn on entering the decision's vertex: none at the start, survived since then.
    const json& danger = decision["danger"];
    if (k == 0) {
      EXPECT_TRUE(danger.is_null()) << at;
      continue;
    }
    EXPECT_LE(danger["level"].get<int>(), tau) << at;
    EXPECT_TRUE(danger["survived"].get<bool>()) << at;
    EXPECT_EQ(danger["image"], document["vertices"][index.at(decision["vertex"].get<std::string>())]["image"]) << at;
  }
  const json& record = document["record"];
  const json& last = document["last_entry"];
  if (record["end"] == "stranded" || decisions.empty()) {
    EXPECT_TRUE(last.is_null()) << where;
    return;
  }
  EXPECT_EQ(last["step"], record["steps"]) << where;
  EXPECT_EQ(last["vertex"], record["final_vertex"]) << where;
  EXPECT_EQ(last["time"], record["time"]) << where;
  EXPECT_EQ(last["danger"]["survived"].get<bool>(), record["end"] != "hazard") << where;
  EXPECT_EQ(last["danger"]["level"].get<int>() > tau, record["end"] == "hazard") << where;
  if (record["end"] != "step-cap") { // the team observes only where it goes on
    EXPECT_TRUE(last["observations"].empty()) << where;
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
          const PoolImage& image = experiment.observations().image(world.image(observation.vertex));
          EXPECT_EQ(observation.sensed.vision,
                    cell.modality.uses_vision() ? testing::kSmallVisionPredictions[image.dataset_index] : 0)
              << where;
          const std::uint32_t said = cell.modality.uses_language() ? static_cast<std::uint32_t>(cell.modality.words) : 0;
          EXPECT_EQ(observation.sensed.words.size(),
                    std::min(said, experiment.observations().word_count(world.image(observation.vertex))))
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
          EXPECT_EQ(danger.level, danger_on_entry(experiment, world.run, entry.event.vertex, danger.visit,
                                                  world.image(entry.event.vertex)))
              << where;
          EXPECT_EQ(danger.survived, danger.level <= cell.tau) << where;
          EXPECT_EQ(danger.image, world.image(entry.event.vertex)) << where;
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

// On the fire grid missions end at an exit and in the fire: every document's structured keys agree
// with the rest of it, read back as the very doubles of the trace, and the last draw kills exactly
// when the mission ended in the hazard.
TEST_F(MissionTraceTest, TheJsonCarriesEveryStepsBeliefsArcObservationsAndDanger) {
  const auto loaded = load(testing::fire_grid_scenario(inputs, R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "VL-2", "oracle"]
)"));
  const Experiment& experiment = *loaded->experiment;
  std::map<std::string, int> ends;
  std::size_t words = 0;
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    for (std::uint64_t run = 0; run < 12; ++run) {
      std::vector<TraceEntry> trace;
      const MissionRecord record = replay_mission(experiment, registry, c, run, &trace);
      const json document = json::parse(mission_trace_json(experiment, c, run, record, trace));
      expect_structured_json(document);
      ++ends[document["record"]["end"].get<std::string>()];
      std::size_t k = 0;
      for (const TraceEntry& entry : trace) {
        if (entry.decision) {
          EXPECT_EQ(document["decisions"][k++]["beliefs"].get<std::vector<DangerPmf>>(), entry.decision->beliefs);
        }
      }
      for (const json& decision : document["decisions"]) {
        for (const json& observation : decision["observations"]) {
          EXPECT_EQ(observation["vision"].is_null(), !experiment.cells()[c].modality.uses_vision());
          for (const json& word : observation["words"]) {
            ++words;
            EXPECT_FALSE(word["keyword"].get<std::string>().empty());
            EXPECT_GE(word["level"].get<int>(), 1);
          }
        }
      }
    }
  }
  EXPECT_GT(ends["exit"], 0);
  EXPECT_GT(ends["hazard"], 0);
  EXPECT_GT(words, 0u);
}

// At the step cap the team has entered a vertex and observed from it, and no decision follows.
TEST_F(MissionTraceTest, TheLastEntryAtTheStepCapHoldsItsDangerAndObservations) {
  std::string text = inputs.scenario_text(SmallInputs::kPlanners, "step_cap = 1");
  text = std::regex_replace(text, std::regex("taus = \\[2, 4\\]"), "taus = [5]"); // τ = 5: nothing kills
  const auto loaded = load(text);
  const Experiment& experiment = *loaded->experiment;
  const std::size_t cell = experiment.require_cell("risk-aware", "vision", 5);
  std::vector<TraceEntry> trace;
  const MissionRecord record = replay_mission(experiment, registry, cell, 0, &trace);
  ASSERT_EQ(record.end, MissionEnd::step_cap);
  const json document = json::parse(mission_trace_json(experiment, cell, 0, record, trace));
  expect_structured_json(document);
  ASSERT_EQ(document["decisions"].size(), 1u);
  const json& last = document["last_entry"];
  EXPECT_EQ(last["step"], 1);
  EXPECT_EQ(last["vertex"], document["path"][1]);
  EXPECT_TRUE(last["danger"]["survived"].get<bool>());
  ASSERT_FALSE(last["observations"].empty()); // e, beyond the first vertex, comes into sight
  for (const json& observation : last["observations"]) {
    EXPECT_EQ(document["decisions"][0]["observed"][*experiment.graph().find(observation["vertex"].get<std::string>())], 0);
    EXPECT_FALSE(observation["vision"].is_null());
  }
}

} // namespace
} // namespace hazsim
