// One mission: beliefs per modality against hand-computed values, survival draws, the event
// sequence, and the ways a mission ends.

#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/results/mission_trace_json.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

// Follows a fixed list of vertex ids (parameter `path`, comma-separated, without the start);
// "stop" returns kNoVertex; "crash" throws a std::runtime_error, as a buggy plug-in might.
class ScriptedPlanner final : public Planner {
public:
  explicit ScriptedPlanner(std::string path) {
    std::stringstream stream(path);
    for (std::string id; std::getline(stream, id, ',');) {
      path_.push_back(id);
    }
  }
  void begin_mission(const MissionStart&) override { next_ = 0; }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    const std::string& id = path_[next_ % path_.size()];
    ++next_;
    if (id == "stop") {
      return kNoVertex;
    }
    if (id == "crash") {
      throw std::runtime_error("the scripted planner crashed");
    }
    return *query.graph.find(id);
  }

private:
  std::vector<std::string> path_;
  std::size_t next_ = 0;
};

PlannerRegistry test_registry() {
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  registry.add("scripted", "follows a fixed path", {ParameterSpec::text("path", "", {}, "the vertex ids to walk")},
               [](const PlannerParameters& parameters) {
                 return std::make_unique<ScriptedPlanner>(parameters.text("path"));
               });
  return registry;
}

class MissionTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = test_registry();

  std::unique_ptr<LoadedExperiment> load(const std::string& text) {
    return load_experiment(inputs.write_scenario(text), inputs.files, registry);
  }
  static std::string scripted(const std::string& path, const std::string& modalities = "\"no-sensor\"") {
    return "\n[[planners]]\nname = \"scripted\"\npath = \"" + path + "\"\nmodalities = [" + modalities + "]\n";
  }
};

// p(d | estimates) ∝ Π l(y | d) under the uniform prior, by hand.
DangerPmf posterior_by_hand(const std::vector<std::pair<const LikelihoodMatrix*, int>>& estimates) {
  DangerPmf pmf{};
  double total = 0;
  for (int d = 1; d <= kDangerLevels; ++d) {
    double product = 0.2;
    for (const auto& [likelihood, y] : estimates) {
      product *= (*likelihood)(y, d);
    }
    pmf[static_cast<std::size_t>(d - 1)] = product;
    total += product;
  }
  for (double& p : pmf) {
    p /= total;
  }
  return pmf;
}

void expect_pmf_near(const DangerPmf& actual, const DangerPmf& expected, double tolerance = 1e-12) {
  for (std::size_t d = 0; d < actual.size(); ++d) {
    EXPECT_NEAR(actual[d], expected[d], tolerance) << "level " << d + 1;
  }
}

TEST_F(MissionTest, VisionBeliefIsTheNormalisedLikelihoodRow) {
  const auto loaded = load(inputs.scenario_text());
  const ObservationModel& model = loaded->experiment->observations();
  const LikelihoodMatrix vision = testing::small_vision_cache().likelihood.mean;
  std::vector<std::uint32_t> scratch;
  RandomStream words(1, RandomPurpose::test);
  // Pool image 2 is dataset image 2, whose CNN estimate is 5.
  ASSERT_EQ(model.image(2).vision, 5);
  const DangerPmf belief = model.observe(*parse_modality("vision"), 2, words, scratch);
  expect_pmf_near(belief, DangerPmf{0.075, 0.075, 0.075, 0.075, 0.7});
  expect_pmf_near(belief, posterior_by_hand({{&vision, 5}}));
  EXPECT_NEAR(survival_probability(belief, 4), 0.3, 1e-12);
}

TEST_F(MissionTest, VisionLanguageFusesEveryWordSaid) {
  const auto loaded = load(inputs.scenario_text());
  const ObservationModel& model = loaded->experiment->observations();
  const LikelihoodMatrix vision = testing::small_vision_cache().likelihood.mean;
  const LikelihoodMatrix language = testing::small_language_cache(inputs.dataset).likelihood.mean;
  std::vector<std::uint32_t> scratch;
  // Image 2's usable words are fire (5), smoke (4), heat (5); "burning hall" has two words.
  ASSERT_EQ(model.word_count(2), 3u);
  RandomStream words(3, RandomPurpose::test);
  ObservationDetail detail;
  const DangerPmf all = model.observe(*parse_modality("VL-3"), 2, words, scratch, &detail);
  ASSERT_EQ(detail.words.size(), 3u);
  EXPECT_EQ(detail.vision, 5);
  expect_pmf_near(all, posterior_by_hand({{&vision, 5}, {&language, 5}, {&language, 4}, {&language, 5}}));
  // By hand: d = 5 gets 0.7 · 0.6 · 0.1 · 0.6 = 0.0252 of the total 0.025875.
  EXPECT_NEAR(all[4], 0.0252 / 0.025875, 1e-12);

  // L-1 says the first of the words VL-3 would say with the same stream.
  RandomStream again(3, RandomPurpose::test);
  ObservationDetail one;
  const DangerPmf single = model.observe(*parse_modality("L-1"), 2, again, scratch, &one);
  ASSERT_EQ(one.words.size(), 1u);
  EXPECT_EQ(one.words[0], detail.words[0]);
  EXPECT_EQ(one.vision, 0);
  expect_pmf_near(single, posterior_by_hand({{&language, one.words[0].second}}));
  const auto& keywords = inputs.dataset.keywords();
  for (const auto& [keyword, estimate] : detail.words) {
    EXPECT_EQ(keywords[keyword].image, 2u);
    EXPECT_EQ(keywords[keyword].text.find(' '), std::string::npos);
  }
}

TEST_F(MissionTest, KnowledgeModalitiesKnowTheWholeMapFromTheStart) {
  const auto loaded = load(inputs.scenario_text());
  const ObservationModel& model = loaded->experiment->observations();
  // Dataset image 3: votes {0, 3, 3, 3, 6}, mode 5.
  expect_pmf_near(model.initial_belief(*parse_modality("full-knowledge"), 3), DangerPmf{0, 0, 0, 0, 1});
  expect_pmf_near(model.initial_belief(*parse_modality("oracle"), 3), DangerPmf{0, 0.2, 0.2, 0.2, 0.4});
  expect_pmf_near(model.initial_belief(*parse_modality("no-sensor"), 3), DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2});
}

TEST_F(MissionTest, MissionBeliefsFollowTheModality) {
  const auto loaded = load(inputs.scenario_text());
  const Experiment& experiment = *loaded->experiment;
  World world;
  sample_world(experiment, 5, world);
  const VertexIndex b = *experiment.graph().find("b");
  const VertexIndex e = *experiment.graph().find("e");
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const Cell& cell = experiment.cells()[c];
    const PlannerSpec& spec = experiment.scenario().planners[cell.planner];
    const auto planner = registry.create(spec.name, spec.parameters);
    MissionWorkspace workspace;
    std::vector<TraceEntry> trace;
    simulate_mission(experiment, c, world, *planner, workspace, &trace);
    const PoolImage& image = experiment.observations().image(world.image(b));
    const DangerPmf& belief = workspace.belief[b]; // b is observed from the start s
    switch (cell.modality.kind) {
    case ModalityKind::no_sensor: expect_pmf_near(belief, DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2}); break;
    case ModalityKind::oracle: expect_pmf_near(belief, image.truth); break;
    case ModalityKind::full_knowledge: expect_pmf_near(belief, testing::one_hot(image.mode)); break;
    case ModalityKind::vision: {
      const LikelihoodMatrix vision = testing::small_vision_cache().likelihood.mean;
      expect_pmf_near(belief, posterior_by_hand({{&vision, image.vision}}));
      break;
    }
    default: // words were said: the belief moved away from the prior
      EXPECT_GT(*std::max_element(belief.begin(), belief.end()), 0.2 + 1e-9) << experiment.cell_name(c);
    }
    if (cell.modality.knows_map()) {
      const PoolImage& exit_image = experiment.observations().image(world.image(e));
      expect_pmf_near(workspace.belief[e], experiment.observations().initial_belief(cell.modality, world.image(e)));
      EXPECT_EQ(exit_image.mode, 1);
    }
    EXPECT_DOUBLE_EQ(workspace.survival[b], survival_probability(belief, cell.tau));
  }
}

// The success rate of a forced path is Π s_j over the vertices entered (per-transition world:
// every entry draws anew; static world: once per vertex).
void expect_rate(const SweepOutcome& outcome, std::size_t cell, double probability) {
  const double n = static_cast<double>(outcome.totals[cell].runs);
  const double rate = static_cast<double>(outcome.totals[cell].successes) / n;
  const double sigma = std::sqrt(probability * (1 - probability) / n);
  EXPECT_NEAR(rate, probability, 3 * sigma) << "cell " << cell;
}

TEST_F(MissionTest, SurvivalOfAForcedPathIsTheProductOfSurvivals) {
  // Fixed images: b shows one fire image, e and s calm ones, in every run.
  std::string text = inputs.scenario_text(scripted("b,s,b,e"), "images = \"fixed\"\nworld = \"per-transition\"");
  text = std::regex_replace(text, std::regex("taus = \\[2, 4\\]"), "taus = [3, 4]"); // 0 < s_b < 1
  auto loaded = load(std::regex_replace(text, std::regex("runs = 40"), "runs = 20000"));
  const Experiment& experiment = *loaded->experiment;
  const SweepOutcome outcome = run_sweep(experiment, registry);
  const auto survival = [&](const char* id, int tau) {
    const VertexIndex v = *experiment.graph().find(id);
    return survival_probability(experiment.observations().image(experiment.fixed_images()[v]).truth, tau);
  };
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const int tau = experiment.cells()[c].tau;
    const double s_b = survival("b", tau);
    ASSERT_GT(s_b, 0.0);
    ASSERT_LT(s_b, 1.0);
    expect_rate(outcome, c, s_b * survival("s", tau) * s_b * survival("e", tau));
  }
  // The static world draws b once: entering it twice costs s_b, not s_b².
  auto static_loaded = load(std::regex_replace(std::regex_replace(text, std::regex("runs = 40"), "runs = 20000"),
                                               std::regex("per-transition"), "static"));
  const SweepOutcome static_outcome = run_sweep(*static_loaded->experiment, registry);
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const int tau = experiment.cells()[c].tau;
    expect_rate(static_outcome, c, survival("b", tau) * survival("s", tau) * survival("e", tau));
  }
}

TEST_F(MissionTest, PerRunImagesAverageTheProduct) {
  const std::string text = inputs.scenario_text(scripted("b,e"));
  auto loaded = load(std::regex_replace(text, std::regex("runs = 40"), "runs = 20000"));
  const Experiment& experiment = *loaded->experiment;
  const SweepOutcome outcome = run_sweep(experiment, registry);
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const int tau = experiment.cells()[c].tau;
    double expected = 0;
    double variance = 0;
    World world;
    for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
      sample_world(experiment, run, world);
      double p = 1;
      for (const char* id : {"b", "e"}) {
        p *= survival_probability(experiment.observations().image(world.image(*experiment.graph().find(id))).truth, tau);
      }
      expected += p;
      variance += p * (1 - p);
    }
    const double n = static_cast<double>(experiment.scenario().runs);
    const double rate = static_cast<double>(outcome.totals[c].successes) / n;
    EXPECT_NEAR(rate, expected / n, 3 * std::sqrt(variance) / n);
  }
}

TEST_F(MissionTest, EventsComeInTimeThenSequenceOrder) {
  const auto loaded = load(inputs.scenario_text(scripted("a,e")));
  const Experiment& experiment = *loaded->experiment;
  std::vector<TraceEntry> trace;
  const MissionRecord record = replay_mission(experiment, registry, 1, 0, &trace); // τ = 4
  std::vector<std::string> kinds;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    kinds.emplace_back(event_name(trace[i].event.kind));
    if (i > 0) {
      EXPECT_GT(trace[i].event.sequence, trace[i - 1].event.sequence);
      EXPECT_GE(trace[i].event.time, trace[i - 1].event.time);
    }
  }
  if (record.success()) {
    EXPECT_EQ(kinds, (std::vector<std::string>{"observe", "replan", "depart", "arrive", "survival", "observe",
                                               "replan", "depart", "arrive", "survival", "exit"}));
    EXPECT_EQ(record.steps, 2u);
    EXPECT_DOUBLE_EQ(record.path_length, 2 * std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(record.time, 2 * std::sqrt(2.0)); // speed 1 m/s
    EXPECT_EQ(experiment.graph().vertex(record.final_vertex).id, "e");
  } else {
    EXPECT_EQ(kinds.back(), "death");
  }
  EXPECT_THAT(format_trace(experiment, trace), HasSubstr("depart"));
}

// A link with a time takes that time at any walking speed; shortest-path counts it as the distance
// walked in that time, so a slow flight of stairs makes the other way the shorter.
TEST_F(MissionTest, ALinkWithATimeTakesItsTimeAndShortestPathGoesRoundIt) {
  std::string map = testing::diamond_map_json();
  const std::string plain = R"({"source": "s", "target": "a"})";
  map.replace(map.find(plain), plain.size(), R"({"source": "s", "target": "a", "kind": "stairs", "time": 10})");
  testing::write_text(inputs.dir / "timed.json", map);
  std::string text = inputs.scenario_text(scripted("a,e") + R"(
[[planners]]
name = "shortest-path"
metric = "length"
modalities = ["no-sensor"]
)", "speed = 2.0\nstep_cap = 4\n");
  text.replace(text.find("diamond.json"), 12, "timed.json");
  const auto loaded = load(text);
  const Experiment& experiment = *loaded->experiment;
  const double diagonal = std::sqrt(2.0);
  for (std::uint64_t run = 0; run < 8; ++run) {
    const MissionRecord scripted_record = replay_mission(experiment, registry, 0, run, nullptr); // scripted, τ = 2
    if (scripted_record.success()) {
      EXPECT_DOUBLE_EQ(scripted_record.time, 10 + diagonal / 2); // the stairs' 10 s, then √2 m at 2 m/s
      EXPECT_DOUBLE_EQ(scripted_record.path_length, 2 * diagonal); // the stairs' length is still derived
    }
    std::vector<TraceEntry> trace;
    const MissionRecord shortest = replay_mission(experiment, registry, 2, run, &trace); // shortest-path, τ = 2
    ASSERT_GE(trace.size(), 3u);
    const auto depart = std::find_if(trace.begin(), trace.end(),
                                     [](const TraceEntry& e) { return e.event.kind == EventKind::depart; });
    ASSERT_NE(depart, trace.end());
    EXPECT_EQ(experiment.graph().vertex(experiment.graph().arc(depart->event.arc).target).id, "b") << run;
    (void)shortest;
  }
}

TEST_F(MissionTest, EndsAtTheStepCapAndWhenStranded) {
  std::string text = inputs.scenario_text(scripted("a,s"), "step_cap = 5");
  text = std::regex_replace(text, std::regex("taus = \\[2, 4\\]"), "taus = [5]"); // τ = 5: nothing kills
  auto loaded = load(text);
  const MissionRecord capped = replay_mission(*loaded->experiment, registry, 0, 0);
  EXPECT_EQ(capped.end, MissionEnd::step_cap);
  EXPECT_EQ(capped.steps, 5u);
  EXPECT_FALSE(capped.success());
  auto stranded_loaded = load(std::regex_replace(inputs.scenario_text(scripted("a,stop")), std::regex("taus = \\[2, 4\\]"),
                                                 "taus = [5]"));
  const MissionRecord stranded = replay_mission(*stranded_loaded->experiment, registry, 0, 0);
  EXPECT_EQ(stranded.end, MissionEnd::stranded);
  EXPECT_EQ(stranded.steps, 1u);
  EXPECT_EQ(stranded_loaded->experiment->graph().vertex(stranded.final_vertex).id, "a");
}

// The decisions a trace keeps: one per planner call, each with the ŝ and observed flags the
// planner saw. A vertex's belief is set once, when it is observed, so at every decision an observed
// vertex already has its final ŝ and an unobserved one the prior's.
TEST_F(MissionTest, TraceKeepsTheBeliefsBehindEveryDecision) {
  const auto loaded = load(inputs.scenario_text());
  const Experiment& experiment = *loaded->experiment;
  const Graph& graph = experiment.graph();
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const Cell& cell = experiment.cells()[c];
    const PlannerSpec& spec = experiment.scenario().planners[cell.planner];
    const auto planner = registry.create(spec.name, spec.parameters);
    World world;
    sample_world(experiment, 3, world);
    MissionWorkspace workspace;
    std::vector<TraceEntry> trace;
    const MissionRecord record = simulate_mission(experiment, c, world, *planner, workspace, &trace);
    std::vector<VertexIndex> path{world.start};
    std::vector<const TraceEntry*> decisions;
    for (const TraceEntry& entry : trace) {
      if (entry.event.kind == EventKind::arrive) {
        path.push_back(entry.event.vertex);
      }
      if (entry.decision) {
        EXPECT_EQ(entry.event.kind, EventKind::replan);
        decisions.push_back(&entry);
      }
    }
    ASSERT_EQ(decisions.size(), record.replans) << experiment.cell_name(c);
    const double prior = survival_probability(experiment.observations().initial_belief(cell.modality, 0), cell.tau);
    for (std::size_t k = 0; k < decisions.size(); ++k) {
      const TraceDecision& decision = *decisions[k]->decision;
      EXPECT_EQ(decision.step, k);
      EXPECT_EQ(decisions[k]->event.vertex, path[k]);
      EXPECT_EQ(decision.chosen, path[k + 1]); // the built-ins never strand on this map
      ASSERT_EQ(decision.survival.size(), graph.vertex_count());
      ASSERT_EQ(decision.observed.size(), graph.vertex_count());
      for (ArcIndex a : graph.out_arcs(path[k])) {
        EXPECT_EQ(decision.observed[graph.arc(a).target], 1) << "out-neighbours are observed before the choice";
      }
      for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
        EXPECT_EQ(decision.survival[v], decision.observed[v] ? workspace.survival[v] : prior)
            << experiment.cell_name(c) << " decision " << k << " vertex " << graph.vertex(v).id;
        if (k > 0 && decisions[k - 1]->decision->observed[v]) {
          EXPECT_EQ(decision.observed[v], 1) << "a vertex stays observed";
        }
      }
    }
  }
}

TEST_F(MissionTest, AStrandedDecisionHasNoChosenVertexInTheTraceOrItsJson) {
  // a is calm (levels 1 and 2 only): the team survives it at τ = 4, then the planner gives up.
  auto loaded = load(inputs.scenario_text(scripted("a,stop", "\"vision\"")));
  const Experiment& experiment = *loaded->experiment;
  const std::size_t cell = experiment.cells().size() - 1; // the scripted planner's vision cell at τ = 4
  std::vector<TraceEntry> trace;
  const MissionRecord record = replay_mission(experiment, registry, cell, 0, &trace);
  ASSERT_EQ(record.end, MissionEnd::stranded);
  std::vector<TraceDecision> decisions;
  for (const TraceEntry& entry : trace) {
    if (entry.decision) {
      decisions.push_back(*entry.decision);
    }
  }
  ASSERT_EQ(decisions.size(), 2u);
  EXPECT_EQ(decisions[0].chosen, *experiment.graph().find("a"));
  EXPECT_EQ(decisions[1].chosen, kNoVertex);

  const auto document = nlohmann::json::parse(mission_trace_json(experiment, cell, 0, record, trace));
  ASSERT_EQ(document["decisions"].size(), 2u);
  EXPECT_EQ(document["record"]["replans"], 2);
  const auto& json_decision = document["decisions"][1];
  EXPECT_EQ(json_decision["step"], 1);
  EXPECT_EQ(json_decision["vertex"], "a");
  EXPECT_TRUE(json_decision["chosen"].is_null());
  EXPECT_TRUE(json_decision["arc"].is_null());
  EXPECT_TRUE(document["last_entry"].is_null()); // the mission ended where it stood
  EXPECT_EQ(document["decisions"][0]["arc"]["target"], "a");
  EXPECT_EQ(document["decisions"][0]["chosen"], "a");
  EXPECT_GT(decisions[1].survival[*experiment.graph().find("b")], 0.0); // vision saw fire at b:
  EXPECT_LT(decisions[1].survival[*experiment.graph().find("b")], 1.0); // ŝ_b is not a round number
  // Full precision: the JSON reads back as the very doubles the planner saw.
  EXPECT_EQ(json_decision["survival"].get<std::vector<double>>(), decisions[1].survival);
  EXPECT_EQ(json_decision["observed"].get<std::vector<int>>(),
            std::vector<int>(decisions[1].observed.begin(), decisions[1].observed.end()));
}

TEST_F(MissionTest, APlannerThatJumpsIsAnErrorNamingIt) {
  const std::string text = inputs.scenario_text(
      "\n[[planners]]\nname = \"scripted\"\nlabel = \"jumper\"\npath = \"e\"\nmodalities = [\"no-sensor\"]\n");
  auto loaded = load(text);
  try {
    run_sweep(*loaded->experiment, registry);
    FAIL();
  } catch (const PlannerError& error) {
    EXPECT_THAT(error.what(), HasSubstr("planner 'jumper' (scripted) returned vertex 'e', which is not a neighbour of "
                                        "vertex 's' (run 0, step 0, no-sensor)"));
  }
}

TEST_F(MissionTest, APlannerThatThrowsIsReportedWithItsRunAndStep) {
  const std::string text = inputs.scenario_text(
      "\n[[planners]]\nname = \"scripted\"\nlabel = \"buggy\"\npath = \"a,crash\"\nmodalities = [\"no-sensor\"]\n");
  auto loaded = load(text);
  try {
    run_sweep(*loaded->experiment, registry);
    FAIL();
  } catch (const PlannerError& error) {
    EXPECT_THAT(error.what(), HasSubstr("planner 'buggy' (scripted) failed in next_vertex at run 0, step 1 (vertex "
                                        "'a', no-sensor, τ=2): the scripted planner crashed"));
  }
}

TEST_F(MissionTest, StartingAtAnExitSucceedsAtOnce) {
  const std::string text = std::regex_replace(inputs.scenario_text(), std::regex("start = \"s\""), "start = \"e\"");
  auto loaded = load(text);
  const MissionRecord record = replay_mission(*loaded->experiment, registry, 0, 3);
  EXPECT_TRUE(record.success());
  EXPECT_EQ(record.steps, 0u);
  EXPECT_EQ(record.replans, 0u);
}

} // namespace
} // namespace hazsim
