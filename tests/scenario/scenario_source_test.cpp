// Scenario files that extend others: the merge rules of scenario_source.hpp, chains and cycles,
// every problem named at the file and line it was written at, and the recorded text that
// reproduces the scenario and changes with any file of the chain.

#include "hazsim/scenario/scenario_source.hpp"

#include "hazsim/core/hash.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::input_error_message;
using testing::SmallInputs;
using testing::diamond_map_json;
using testing::write_text;
namespace fs = std::filesystem;

constexpr const char* kBase = R"(name = "base"
description = "the diamond"
seed = 7
runs = 40
taus = [2, 4]
start = "s"

[map]
file = "diamond.json"

[fusion]
likelihood_floor = 0.002

[[segments]]
name = "calm"
vertices = "remaining"
scenes = ["Calm/Room_1"]

[[segments]]
name = "fire"
vertices = ["b"]
scenes = ["Fire/Hall_2"]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
)";

// In a directory of its own, so that the base's relative map path is the base's, not this file's.
constexpr const char* kExtension = R"(extends = "../base.toml"
runs = 9

[[map.vertices]]
id = "x"
x = 3.0
y = 0.0

[[map.links]]
source = "e"
target = "x"
length = 2.0

[[add_planners]]
name = "hindsight"
modalities = ["oracle"]
)";

std::vector<std::string> labels(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const PlannerSpec& planner : scenario.planners) {
    names.push_back(planner.label);
  }
  return names;
}

class ScenarioSourceTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  fs::path write(const std::string& name, const std::string& text) const { return inputs.write_scenario(text, name); }
  Scenario load(const fs::path& file) const { return load_scenario(file, registry); }
  std::string error(const fs::path& file) const { return input_error_message([&] { load(file); }); }
};

TEST_F(ScenarioSourceTest, KeysReplaceTablesMergeAndAddedPlannersAppend) {
  write("base.toml", kBase);
  const Scenario scenario = load(write("more/extended.toml", kExtension));
  EXPECT_EQ(scenario.name, "extended");         // not inherited: it names this file's results
  EXPECT_EQ(scenario.description, "the diamond"); // inherited
  EXPECT_EQ(scenario.seed, 7u);
  EXPECT_EQ(scenario.runs, 9u);                   // replaced
  EXPECT_EQ(scenario.taus, (std::vector<int>{2, 4}));
  EXPECT_EQ(scenario.fusion.likelihood_floor, 0.002);
  // [map] merged key by key: the base's file (beside the base), this file's additions.
  EXPECT_EQ(scenario.graph.vertex_count(), 6u);
  EXPECT_TRUE(scenario.graph.find("x").has_value());
  EXPECT_THAT(scenario.map_source, HasSubstr("diamond.json"));
  EXPECT_EQ(labels(scenario), (std::vector<std::string>{"risk-aware", "shortest-path", "hindsight"}));
  EXPECT_EQ(scenario.baseline, "shortest-path");
  EXPECT_EQ(scenario.segments.size(), 2u);
  EXPECT_EQ(scenario.segments[0].vertices.size(), 5u); // "remaining" took the added vertex too
}

TEST_F(ScenarioSourceTest, ArraysOfTablesReplaceTheBasesAsAWhole) {
  write("base.toml", kBase);
  const std::string planners = "\n[[planners]]\nname = \"shortest-path\"\nlabel = \"baseline\"\nmodalities = "
                               "[\"no-sensor\"]\n";
  EXPECT_EQ(labels(load(write("replace.toml", "extends = \"base.toml\"\nbaseline = \"baseline\"\n" + planners))),
            (std::vector<std::string>{"baseline"}));
  const Scenario both = load(write("both.toml", "extends = \"base.toml\"\nbaseline = \"baseline\"\n" + planners +
                                                    "\n[[add_planners]]\nname = \"risk-aware\"\nmodalities = [\"oracle\"]\n"));
  EXPECT_EQ(labels(both), (std::vector<std::string>{"baseline", "risk-aware"}));
  const Scenario segments = load(write("segments.toml", "extends = \"base.toml\"\n\n[[segments]]\nname = \"all\"\n"
                                                        "vertices = \"remaining\"\nscenes = [\"Fire/Hall_2\"]\n"));
  ASSERT_EQ(segments.segments.size(), 1u);
  EXPECT_EQ(segments.segments[0].name, "all");
}

TEST_F(ScenarioSourceTest, ChainsResolveAndCyclesAreRefusedNamingTheFiles) {
  write("base.toml", kBase);
  write("b.toml", "extends = \"base.toml\"\nruns = 5\n");
  const Scenario chained = load(write("c.toml", "extends = \"b.toml\"\ntaus = [4]\n"));
  EXPECT_EQ(chained.runs, 5u);
  EXPECT_EQ(chained.taus, (std::vector<int>{4}));
  EXPECT_EQ(chained.name, "c");
  EXPECT_EQ(read_scenario_source(inputs.dir / "c.toml").chain.size(), 3u);
  write("loop-a.toml", "extends = \"loop-b.toml\"\n");
  write("loop-b.toml", "seed = 1\nextends = \"loop-a.toml\"\n");
  EXPECT_THAT(error(inputs.dir / "loop-a.toml"),
              HasSubstr("loop-b.toml: line 2 (extends): 'loop-a.toml' closes a cycle of extends: loop-a.toml → "
                        "loop-b.toml → loop-a.toml"));
  EXPECT_THAT(error(write("self.toml", "extends = \"./self.toml\"\n")),
              HasSubstr("self.toml: line 1 (extends): './self.toml' closes a cycle of extends: self.toml → self.toml"));
}

TEST_F(ScenarioSourceTest, ProblemsNameTheFileAndLineTheyWereWrittenIn) {
  const fs::path extended = inputs.dir / "more" / "extended.toml";
  const auto with_base = [&](const std::string& base) {
    write("base.toml", base);
    write("more/extended.toml", kExtension);
    return error(extended);
  };
  const std::string base_file = (inputs.dir / "more" / ".." / "base.toml").string();
  EXPECT_THAT(with_base("sensing_rnage = 2\n" + std::string(kBase)),
              HasSubstr(base_file + ": line 1 (sensing_rnage): unknown key 'sensing_rnage'; did you mean 'sensing_range'?"));
  std::string bad_modality = kBase;
  bad_modality.replace(bad_modality.find("\"vision\""), 8, "\"VL10\"");
  EXPECT_THAT(with_base(bad_modality), HasSubstr(base_file + ": line 26 (planners[0].modalities[1]): unknown modality "
                                                 "'VL10'"));
  EXPECT_THAT(with_base("seed = \n"), HasSubstr(base_file + ": line 1"));
  write("base.toml", kBase);
  std::string zero_runs = kExtension;
  zero_runs.replace(zero_runs.find("runs = 9"), 8, "runs = 0");
  EXPECT_THAT(error(write("more/extended.toml", zero_runs)),
              HasSubstr(extended.string() + ": line 2 (runs): 0 is out of range"));
  EXPECT_THAT(error(write("missing.toml", "extends = \"nowhere.toml\"\n")),
              HasSubstr("missing.toml: line 1 (extends): '" + (inputs.dir / "nowhere.toml").string() +
                        "' is not a readable file"));
  EXPECT_THAT(error(write("number.toml", "extends = 3\n")), HasSubstr("number.toml: line 1 (extends): must be a string"));
  EXPECT_THAT(error(write("typo.toml", "extend = \"base.toml\"\n")),
              HasSubstr("typo.toml: line 1 (extend): unknown key 'extend'; did you mean 'extends'?"));
  EXPECT_THAT(error(write("added.toml", "extends = \"base.toml\"\nadd_planners = 1\n")),
              HasSubstr("added.toml: line 2 (add_planners): must be an array of tables"));
}

TEST_F(ScenarioSourceTest, ChecksAgainstTheDataNameTheBaseFile) {
  std::string train_scene = kBase;
  train_scene.replace(train_scene.find("Fire/Hall_2"), 11, "Train/Other_3");
  write("base.toml", train_scene);
  const fs::path extended = write("more/extended.toml", kExtension);
  EXPECT_THAT(input_error_message([&] { load_experiment(extended, inputs.files, registry); }),
              HasSubstr((inputs.dir / "more" / ".." / "base.toml").string() +
                        ": line 22 (segments[1].scenes[0]): scene 'Train/Other_3' is in the train split"));
}

TEST_F(ScenarioSourceTest, TheRecordedTextIsTheMergedScenarioAndSweepsTheSame) {
  const fs::path base = write("base.toml", kBase);
  const fs::path extended = write("more/extended.toml", kExtension);
  EXPECT_EQ(read_scenario_source(base).text, kBase); // a file that extends nothing is recorded as it is
  const ScenarioSource source = read_scenario_source(extended);
  EXPECT_THAT(source.text, StartsWith("# The scenario " + extended.string() + " with its extends resolved"));
  EXPECT_THAT(source.text, HasSubstr("(sha256 " + sha256_bytes(kExtension) + ")"));
  EXPECT_THAT(source.text, HasSubstr("#   extends " + (inputs.dir / "more" / ".." / "base.toml").string() +
                                     " (sha256 " + sha256_bytes(kBase) + ")"));
  EXPECT_THAT(source.text, HasSubstr("file = '../diamond.json'")); // relative to the extending file
  EXPECT_THAT(source.text, HasSubstr("name = 'extended'"));
  EXPECT_THAT(source.text, Not(HasSubstr("extends =")));
  EXPECT_THAT(source.text, Not(HasSubstr("add_planners")));
  // Saved beside the extending file, the text is the same scenario.
  const Scenario original = load(extended);
  EXPECT_EQ(original.text, source.text);
  const Scenario copy = load(write("more/copy.toml", source.text));
  auto resolved = [](const Scenario& scenario) {
    nlohmann::json json = nlohmann::json::parse(resolved_scenario_json(scenario));
    for (const char* key : {"file", "sha256", "map"}) { // the map's path is spelt from another directory
      json.erase(key);
    }
    return json;
  };
  EXPECT_EQ(resolved(copy), resolved(original));
  EXPECT_EQ(copy.graph.vertex_count(), original.graph.vertex_count());
}

TEST_F(ScenarioSourceTest, TheInputsKeyChangesWithTheBaseFile) {
  write("base.toml", kBase);
  const fs::path extended = write("more/extended.toml", kExtension);
  const auto key = [&] { return sweep_inputs_key(*load_experiment(extended, inputs.files, registry)->experiment); };
  const std::string before = key();
  EXPECT_EQ(key(), before);
  write("base.toml", "# a comment changes no value, but the base's text\n" + std::string(kBase));
  const std::string commented = key();
  EXPECT_NE(commented, before);
  std::string seeded = kBase;
  seeded.replace(seeded.find("seed = 7"), 8, "seed = 8");
  write("base.toml", seeded);
  EXPECT_NE(key(), commented);
}

TEST_F(ScenarioSourceTest, TheInputsKeyFollowsTheMapsContentAndTheOverridesNotHowThePathIsTyped) {
  write("base.toml", kBase);
  const fs::path extended = write("more/extended.toml", kExtension);
  const auto key = [&](const fs::path& file, const ScenarioOverrides& overrides = {}) {
    return sweep_inputs_key(*load_experiment(file, inputs.files, registry, overrides)->experiment);
  };
  const fs::path base = inputs.dir / "base.toml";
  EXPECT_EQ(key(inputs.dir / "more" / ".." / "." / "base.toml"), key(base));
  const std::string before = key(extended);
  EXPECT_NE(key(extended, ScenarioOverrides{.runs = 10}), before) << "--runs is part of what a sweep asked for";
  EXPECT_NE(key(extended, ScenarioOverrides{.records = RecordsMode::none}), before);
  std::string longer = diamond_map_json();
  longer.replace(longer.find("\"length\": 3"), 11, "\"length\": 4");
  write_text(inputs.dir / "diamond.json", longer);
  EXPECT_NE(key(extended), before) << "the map is in the key by its content, not its name";
}

} // namespace
} // namespace hazsim
