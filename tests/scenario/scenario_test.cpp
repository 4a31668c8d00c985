// Scenario files: what they resolve to, and every error with its key and line.

#include "hazsim/core/error.hpp"
#include "hazsim/scenario/experiment.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::SmallInputs;

class ScenarioTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::unique_ptr<LoadedExperiment> load(const std::string& text) {
    return load_experiment(inputs.write_scenario(text), inputs.files, registry);
  }

  // The one-line message of the InputError that loading `text` raises.
  std::string error(const std::string& text) {
    try {
      load(text);
    } catch (const InputError& failure) {
      return failure.what();
    }
    ADD_FAILURE() << "no InputError for:\n" << text;
    return "";
  }

  std::string with(const std::string& from, const std::string& to, std::string text = "") {
    if (text.empty()) {
      text = inputs.scenario_text();
    }
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  }
};

// "line N" of the first line of `text` that contains `needle`.
std::string line_of(const std::string& text, const std::string& needle) {
  std::istringstream stream(text);
  int number = 0;
  for (std::string line; std::getline(stream, line);) {
    ++number;
    if (line.find(needle) != std::string::npos) {
      return "line " + std::to_string(number);
    }
  }
  return "not found";
}

TEST_F(ScenarioTest, ResolvesCellsSegmentsAndDefaults) {
  const auto loaded = load(inputs.scenario_text());
  const Experiment& experiment = *loaded->experiment;
  const Scenario& scenario = experiment.scenario();
  EXPECT_EQ(scenario.name, "small");
  EXPECT_EQ(scenario.runs, 40u);
  EXPECT_EQ(scenario.step_cap, 4u * 5u); // 4·|V|
  EXPECT_EQ(scenario.world, WorldModel::per_transition);
  EXPECT_EQ(scenario.baseline, "shortest-path"); // taken by default from the planner of that label
  ASSERT_EQ(experiment.cells().size(), (6u + 1u) * 2u);
  EXPECT_EQ(experiment.cell_name(0), "risk-aware/no-sensor/τ=2");
  EXPECT_EQ(experiment.cell_name(3), "risk-aware/vision/τ=4");
  EXPECT_EQ(experiment.baseline_cell(3), std::optional<std::size_t>(13));
  EXPECT_EQ(experiment.baseline_cell(13), std::nullopt);
  EXPECT_EQ(experiment.pool(0).size(), 2u); // Calm/Room_1
  EXPECT_EQ(experiment.observations().image_count(), 4u);
  EXPECT_EQ(scenario.segment_of_vertex[*scenario.graph.find("b")], 1u);
  EXPECT_TRUE(experiment.vision_is_surrogate());
  EXPECT_THAT(resolved_scenario_json(scenario), HasSubstr(R"("world":"per-transition")"));
}

TEST_F(ScenarioTest, TheBaselineMayBeAnyPlannerAndModality) {
  // Cells: risk-aware's six modalities × τ ∈ {2, 4}, then shortest-path's (12, 13).
  const auto vision = load(inputs.scenario_text(SmallInputs::kPlanners, "baseline = \"risk-aware/vision\""));
  EXPECT_EQ(vision->experiment->cell_name(2), "risk-aware/vision/τ=2");
  EXPECT_EQ(vision->experiment->baseline_cell(0), std::optional<std::size_t>(2));
  EXPECT_EQ(vision->experiment->baseline_cell(13), std::optional<std::size_t>(3));
  EXPECT_EQ(vision->experiment->baseline_cell(2), std::nullopt);
  // A label alone is its planner's first modality, as before.
  const auto label = load(inputs.scenario_text(SmallInputs::kPlanners, "baseline = \"risk-aware\""));
  EXPECT_EQ(label->experiment->baseline_cell(3), std::optional<std::size_t>(1));

  std::string text = inputs.scenario_text(SmallInputs::kPlanners, "baseline = \"risk-aware/VL-10\"");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "baseline = ") + " (baseline): planner 'risk-aware' runs no "
                                     "modality 'VL-10' (it runs no-sensor, vision, L-2, VL-2, full-knowledge, oracle)"));
  text = inputs.scenario_text(SmallInputs::kPlanners, "baseline = \"a-star/vision\"");
  EXPECT_THAT(error(text), HasSubstr("(baseline): no planner is labelled 'a-star' (give LABEL or LABEL/MODALITY)"));

  // A command's --baseline: checked the same way, as a usage error naming the option.
  Scenario scenario = load_scenario(inputs.write_scenario(inputs.scenario_text()), registry);
  override_baseline(scenario, "shortest-path/no-sensor", "--baseline");
  EXPECT_EQ(scenario.baseline, "shortest-path/no-sensor");
  try {
    override_baseline(scenario, "shortest-path/vision", "--baseline");
    FAIL();
  } catch (const UsageError& failure) {
    EXPECT_STREQ(failure.what(), "--baseline shortest-path/vision: planner 'shortest-path' runs no modality 'vision' "
                                 "(it runs no-sensor)");
  }
  override_baseline(scenario, "", "--baseline");
  EXPECT_EQ(load_experiment(std::move(scenario), inputs.files)->experiment->baseline_cell(0), std::nullopt);
}

TEST_F(ScenarioTest, RemainingVerticesAndExitsOverride) {
  const std::string text = with(R"(vertices = ["s", "a", "d", "e"])", R"(vertices = "remaining")",
                                with("start = \"s\"", "start = [\"s\", \"a\"]\nexits = [\"e\", \"d\"]"));
  const auto loaded = load(text);
  const Scenario& scenario = loaded->experiment->scenario();
  EXPECT_EQ(scenario.segments[0].vertices.size(), 4u);
  EXPECT_EQ(scenario.starts.size(), 2u);
  EXPECT_EQ(scenario.graph.exits().size(), 2u);
}

TEST_F(ScenarioTest, SyntaxErrorsGiveTheLine) {
  const std::string text = with("seed = 7", "seed = ");
  EXPECT_THAT(error(text), HasSubstr("small.toml: line 2"));
}

TEST_F(ScenarioTest, UnknownKeysAreErrors) {
  std::string text = with("seed = 7", "seed = 7\ncolour = \"red\"");
  EXPECT_THAT(error(text), HasSubstr("small.toml: line 3 (colour): unknown key"));
  text = with(R"(name = "fire")", "name = \"fire\"\nvertexes = [\"b\"]");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "vertexes") + " (segments[1].vertexes): unknown key"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\nformat = \"json\"");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "format") + " (map.format): unknown key"));
  text = with("[map]", "[fusion]\nfloor = 0.1\n[map]");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "floor =") + " (fusion.floor): unknown key"));
  text = with("name = \"risk-aware\"", "name = \"risk-aware\"\nepsilonn = 1e-3");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "epsilonn") + " (planners[0].epsilonn): unknown parameter of planner 'risk-aware'"));
}

TEST_F(ScenarioTest, ATypoNamesTheNearestKnownName) {
  // Top-level keys, a table's keys and the keys of array tables: the keys the reader looked up.
  std::string text = with("seed = 7", "seed = 7\nsensing_rnage = 2");
  EXPECT_THAT(error(text), HasSubstr("small.toml: line 3 (sensing_rnage): unknown key 'sensing_rnage'; did you mean "
                                     "'sensing_range'?"));
  EXPECT_THAT(error(with("seed = 7", "seed = 7\nstep-cap = 20")), HasSubstr("did you mean 'step_cap'?"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\nedgse = \"e.txt\"");
  EXPECT_THAT(error(text), HasSubstr("(map.edgse): unknown key 'edgse'; did you mean 'edges'?"));
  text = with("[map]", "[fusion]\nlikelyhood_floor = 0.1\n[map]");
  EXPECT_THAT(error(text), HasSubstr("(fusion.likelyhood_floor): unknown key 'likelyhood_floor'; did you mean "
                                     "'likelihood_floor'?"));
  text = with("scenes = [\"Fire/Hall_2\"]", "scene = [\"Fire/Hall_2\"]");
  EXPECT_THAT(error(text), HasSubstr("(segments[1].scenes): missing key 'scenes'; is 'scene' (line "));
  // A missing key with a typo of it in the table says so.
  EXPECT_THAT(error(with("seed = 7", "seeed = 7")), HasSubstr("(seed): missing key 'seed'; is 'seeed' (line 2) a typo of it?"));
  // Planner names, planner parameters, the keys every planner table has, and modalities.
  text = inputs.scenario_text("\n[[planners]]\nname = \"riskaware\"\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("unknown planner 'riskaware' (known: forecast, hindsight, optimal, pomcp, risk-aware, shortest-path, "
                                     "spatial); did you mean 'risk-aware'?"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nepsilom = 1e-3\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "epsilom") + " (planners[0].epsilom): unknown parameter of planner "
                                     "'risk-aware' (its parameters: epsilon, search); did you mean 'epsilon'?"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nlable = \"x\"\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "lable") + " (planners[0].lable): unknown key 'lable'; did you mean "
                                     "'label'?"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"VL10\", \"Vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("unknown modality 'VL10' (known: no-sensor, vision, L-k, VL-k, VLt-k with k ≥ 1, "
                                     "full-knowledge, oracle); did you mean 'VL-10'?"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"Vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("unknown modality 'Vision' (known: "));
  EXPECT_THAT(error(text), HasSubstr("); did you mean 'vision'?"));
  // Not every unknown word is a typo.
  EXPECT_THAT(error(with("seed = 7", "seed = 7\ncolour = \"red\"")), Not(HasSubstr("did you mean")));
}

TEST_F(ScenarioTest, WrongTypesAndRangesNameTheKey) {
  EXPECT_THAT(error(with("seed = 7", "seed = \"seven\"")), HasSubstr("line 2 (seed): must be an integer, not a string"));
  EXPECT_THAT(error(with("runs = 40", "runs = 0")), HasSubstr("line 3 (runs): 0 is out of range 1..1000000000000"));
  EXPECT_THAT(error(with("taus = [2, 4]", "taus = [0, 4]")), HasSubstr("line 4 (taus[0]): 0 is out of range 1..5"));
  EXPECT_THAT(error(with("taus = [2, 4]", "taus = [2, 6]")), HasSubstr("line 4 (taus[1]): 6 is out of range 1..5"));
  EXPECT_THAT(error(with("taus = [2, 4]", "taus = [2, 2]")), HasSubstr("(taus[1]): τ = 2 is listed twice"));
  EXPECT_THAT(error(with("taus = [2, 4]", "taus = 3")), HasSubstr("(taus): must be an array, not an integer"));
  EXPECT_THAT(error(with("taus = [2, 4]", "taus = []")), HasSubstr("(taus): must not be empty"));
  EXPECT_THAT(error(with("taus = [2, 4]", "taus = [2.5]")), HasSubstr("(taus[0]): must be an integer, not a float"));
  EXPECT_THAT(error(with("seed = 7", "seed = 7\nworld = \"dynamic\"")),
              HasSubstr("line 3 (world): must be \"per-transition\" or \"static\""));
  EXPECT_THAT(error(with("seed = 7", "seed = 7\nimages = 1")), HasSubstr("(images): must be a string, not an integer"));
  EXPECT_THAT(error(with("seed = 7", "seed = 7\nspeed = -1.0")), HasSubstr("line 3 (speed): must be positive"));
  EXPECT_THAT(error(with("seed = 7", "seed = 7\nstep_cap = 0")), HasSubstr("(step_cap): 0 is out of range"));
  EXPECT_THAT(error(with("seed = 7", "seed = 7\nstep_cap = 1.5")), HasSubstr("(step_cap): must be an integer"));
  EXPECT_THAT(error(with("seed = 7\n", "")), HasSubstr("(seed): missing key 'seed'"));
  EXPECT_THAT(error(with("[map]", "[fusion]\nlikelihood_floor = 2.0\n[map]")),
              HasSubstr("(fusion.likelihood_floor): must lie in (0, 1)"));
  EXPECT_THAT(error(with("start = \"s\"", "start = 1.0")), HasSubstr("(start): a vertex id must be an integer or a string"));
}

TEST_F(ScenarioTest, VerticesStartsAndExits) {
  EXPECT_THAT(error(with("start = \"s\"", "start = \"zz\"")), HasSubstr("line 5 (start): unknown vertex id 'zz'"));
  EXPECT_THAT(error(with("start = \"s\"", "start = [\"s\", \"s\"]")), HasSubstr("(start): vertex 's' is listed twice"));
  EXPECT_THAT(error(with("start = \"s\"", "start = \"s\"\nexits = [\"x\"]")), HasSubstr("line 6 (exits): unknown vertex id 'x'"));
  EXPECT_THAT(error(with("start = \"s\"", "start = \"s\"\nexits = []")), HasSubstr("(exits): must not be empty"));
  // An isolated vertex added by the scenario cannot reach the exit.
  std::string text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.vertices]]\nid = \"z\"\n");
  text = with("start = \"s\"", "start = \"z\"", text);
  text = with(R"(vertices = ["s", "a", "d", "e"])", R"(vertices = ["s", "a", "d", "e", "z"])", text);
  EXPECT_THAT(error(text), HasSubstr("line 5 (start): no exit is reachable from the start 'z'"));
  // A map without exit flags and a scenario without `exits`: no exit at all.
  std::string map = testing::diamond_map_json();
  map.replace(map.find(", \"exit\": true"), std::string(", \"exit\": true").size(), "");
  testing::write_text(inputs.dir / "no_exit.json", map);
  EXPECT_THAT(error(with("file = \"diamond.json\"", "file = \"no_exit.json\"")),
              HasSubstr("small.toml: exits: the map marks no exit and the scenario names none: add `exits = [id, "
                        "…]`"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.vertices]]\nid = \"q\"\ncolour = 1\n");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "colour") + " (map.vertices[0].colour): unknown key"));
}

TEST_F(ScenarioTest, MapAdditionsAreChecked) {
  const std::string add = "file = \"diamond.json\"\n\n[[map.links]]\nsource = \"s\"\ntarget = \"zz\"\n";
  std::string text = with("file = \"diamond.json\"", add);
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "[[map.links]]") + " (map.links[0]): unknown vertex id 'zz'"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.links]]\nsource = \"s\"\ntarget = \"e\"\nlength = -2.0\n");
  EXPECT_THAT(error(text), HasSubstr("(map.links[0]): negative length"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.links]]\nsource = \"s\"\ntarget = \"a\"\n");
  EXPECT_THAT(error(text), HasSubstr("(map.links[0]): duplicate link 's' – 'a'"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.vertices]]\nid = \"a\"\n");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "[[map.vertices]]") + " (map.vertices[0]): duplicate vertex id 'a'"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.vertices]]\nid = \"q\"\nx = 1.0\n");
  EXPECT_THAT(error(text), HasSubstr("(map.vertices[0].y): give both x and y, or neither"));
  text = with("file = \"diamond.json\"", "file = \"diamond.json\"\n\n[[map.vertices]]\nid = \"q\"\nx = nan\ny = 0.0\n");
  EXPECT_THAT(error(text), HasSubstr("(map.vertices[0].x): must be finite"));
  text = with("file = \"diamond.json\"", "file = \"missing.json\"");
  // The scenario's key, not only the file: where the mistake is.
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "file = \"missing.json\"") +
                                     " (map.file): the map file 'missing.json' is not there (looked for "));
  testing::write_text(inputs.dir / "bad.json", R"({"nodes": [{"id": 1}], "links": [{"source": 1, "target": 1}]})");
  EXPECT_THAT(error(with("file = \"diamond.json\"", "file = \"bad.json\"")), HasSubstr("bad.json: links[0]: self-loop"));
}

TEST_F(ScenarioTest, SegmentsCoverEveryVertexOnce) {
  std::string text = with(R"(vertices = ["b"])", R"(vertices = ["b", "a"])");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, R"(vertices = ["b", "a"])") +
                                     " (segments[1].vertices): vertex 'a' is already in segment 'calm'"));
  EXPECT_THAT(error(with(R"(vertices = ["s", "a", "d", "e"])", R"(vertices = ["s", "a", "e"])")),
              HasSubstr("small.toml: segments: vertex 'd' is in no segment"));
  EXPECT_THAT(error(with(R"(vertices = ["b"])", R"(vertices = ["q"])")), HasSubstr("(segments[1].vertices): unknown vertex id 'q'"));
  EXPECT_THAT(error(with(R"(name = "fire")", R"(name = "calm")")), HasSubstr("segment name 'calm' is used twice"));
  EXPECT_THAT(error(with(R"(scenes = ["Fire/Hall_2"])", R"(scenes = ["Hall_2"])")),
              HasSubstr("(segments[1].scenes[0]): a scene is named \"movie/scene\""));
  EXPECT_THAT(error(with(R"(scenes = ["Fire/Hall_2"])", R"(scenes = [])")), HasSubstr("(segments[1].scenes): must not be empty"));
}

TEST_F(ScenarioTest, ScenesMustExistInTheTestSplit) {
  std::string text = with(R"(scenes = ["Fire/Hall_2"])", R"(scenes = ["Fire/Hall_9"])");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "Hall_9") + " (segments[1].scenes[0]): the dataset has no scene 'Fire/Hall_9'"));
  text = with(R"(scenes = ["Fire/Hall_2"])", R"(scenes = ["Fire/Hall_2", "Train/Other_3"])");
  EXPECT_THAT(error(text), HasSubstr("(segments[1].scenes[1]): scene 'Train/Other_3' is in the train split"));
}

TEST_F(ScenarioTest, ModalitiesAndWordCounts) {
  const std::string planners = "\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"vision\", \"VL-4\"]\n";
  std::string text = inputs.scenario_text(planners);
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "VL-4") + " (planners[0].modalities[1]): k = 4 is outside 1..3"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"VL10\"]\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].modalities[0]): unknown modality 'VL10'"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"L-0\"]\n");
  EXPECT_THAT(error(text), HasSubstr("unknown modality 'L-0'"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"vision\", \"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].modalities[1]): modality 'vision' is listed twice"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = []\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].modalities): must not be empty"));
}

TEST_F(ScenarioTest, VisionNeedsAnEstimateOfEveryPoolImage) {
  VisionCache vision = testing::small_vision_cache();
  vision.prediction[3] = 0;
  vision.confidence[3] = DangerPmf{};
  vision.save(inputs.dir / "vision.h5");
  const std::string text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].modalities[0]): vision needs a vision estimate of every pool image, "
                                     "but image test/fire/img3.png"));
}

TEST_F(ScenarioTest, LanguageNeedsAUsableWordOfEveryPoolImage) {
  LanguageCache language = testing::small_language_cache(inputs.dataset);
  for (std::size_t k = 0; k < inputs.dataset.keywords().size(); ++k) {
    if (inputs.dataset.keywords()[k].image == 2 && language.kind[k] == KeywordKind::single_word) {
      language.kind[k] = KeywordKind::out_of_vocabulary; // "fire", "smoke", "heat": no vector, no prediction
      language.prediction[k] = 0;
      language.probabilities[k] = DangerPmf{};
    }
  }
  language.save(inputs.dir / "language.h5");
  const std::string text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"VL-1\"]\n");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "VL-1") + " (planners[0].modalities[0]): VL-1 needs words a human "
                                     "can say about every pool image, but image test/fire/img2.png of scene "
                                     "Fire/Hall_2 has no usable single word"));
}

TEST_F(ScenarioTest, PlannersByNameWithCheckedParameters) {
  std::string text = inputs.scenario_text("\n[[planners]]\nname = \"a-star\"\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].name): unknown planner 'a-star' (known: forecast, hindsight, optimal, pomcp, risk-aware, shortest-path, spatial)"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nepsilon = 2.0\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "epsilon") + " (planners[0].epsilon): must lie in (0, 1)"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nepsilon = [1]\nmodalities = [\"vision\"]\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].epsilon): a planner parameter must be a boolean, integer, float or string"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"vision\"]\n"
                              "[[planners]]\nname = \"risk-aware\"\nmodalities = [\"oracle\"]\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[1].label): planner label 'risk-aware' is used twice"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"vision\"]\n",
                              "baseline = \"nobody\"");
  EXPECT_THAT(error(text), HasSubstr(line_of(text, "baseline") + " (baseline): no planner is labelled 'nobody'"));
  text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = \"vision\"\n");
  EXPECT_THAT(error(text), HasSubstr("(planners[0].modalities): must be an array, not a string"));
}

TEST_F(ScenarioTest, MissingCachesAreNamed) {
  ExperimentFiles files = inputs.files;
  files.vision_cache = (inputs.dir / "none.h5").string();
  try {
    load_experiment(inputs.write_scenario(inputs.scenario_text()), files, registry);
    FAIL();
  } catch (const InputError& failure) {
    EXPECT_THAT(failure.what(), HasSubstr("none.h5: no such file: the scenario's modalities need the vision cache"));
  }
  // A scenario without sensing needs neither cache.
  files.language_cache = (inputs.dir / "none.h5").string();
  const std::string text = inputs.scenario_text("\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"no-sensor\", \"oracle\"]\n");
  EXPECT_NO_THROW(load_experiment(inputs.write_scenario(text), files, registry));
}

TEST(Iros22Scenario, IsThePapersExperimentOnTheSchool) {
  if (!paths::locate_data()) {
    GTEST_SKIP() << "no data directory";
  }
  const Scenario scenario =
      load_scenario(std::filesystem::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "scenarios" / "iros22.toml",
                    PlannerRegistry::with_builtins());
  EXPECT_EQ(scenario.graph.vertex_count(), 54u); // the paper's count: 53 + the gym door
  EXPECT_EQ(scenario.graph.exits().size(), 2u);
  EXPECT_EQ(scenario.runs, 1000u);
  EXPECT_EQ(scenario.taus, (std::vector<int>{1, 2, 3, 4}));
  ASSERT_EQ(scenario.planners.size(), 2u);
  EXPECT_EQ(scenario.planners[0].modalities.size(), 15u);
  EXPECT_EQ(scenario.planners[0].modalities.back().name(), "oracle");
  EXPECT_EQ(scenario.baseline, "shortest-path");
}

} // namespace
} // namespace hazsim
