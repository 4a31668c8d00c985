// The [hazard] section: its keys as read and resolved, every bad value as one line naming its key
// (missions under an evolving hazard: tests/engine/hazard_mission_test.cpp).
#include "hazsim/core/error.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/scenario/scenario_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

class HazardSection : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  Scenario read(const std::string& hazard) {
    return load_scenario(inputs.write_scenario(inputs.scenario_text(std::string(SmallInputs::kPlanners) + hazard)), registry);
  }
  std::string error(const std::string& hazard) {
    try {
      read(hazard);
    } catch (const InputError& failure) {
      return failure.what();
    }
    ADD_FAILURE() << "no InputError for:\n" << hazard;
    return "";
  }
};

TEST_F(HazardSection, AbsentIsTheStaticModelAndLeavesTheResolvedScenarioAsItWas) {
  const Scenario scenario = read("");
  EXPECT_TRUE(scenario.hazard.is_static());
  EXPECT_THAT(resolved_scenario_json(scenario), ::testing::Not(HasSubstr("\"hazard\"")));
  const Scenario said_static = read("\n[hazard]\nmodel = \"static\"\n");
  EXPECT_TRUE(said_static.hazard.is_static());
  EXPECT_THAT(resolved_scenario_json(said_static), ::testing::Not(HasSubstr("\"hazard\"")));
}

TEST_F(HazardSection, LinearSpreadTakesItsKindsPresetAndPerSegmentParameters) {
  const Scenario scenario = read(R"(
[hazard]
model = "linear-spread"
step = 30
kind = "fire"
spread_mean = 0.05

[[hazard.segments]]
segment = "calm"
growth_mean = 0
growth_sd = 0
initial = 1
)");
  const HazardSpec& hazard = scenario.hazard;
  EXPECT_EQ(hazard.model, HazardModel::linear_spread);
  EXPECT_EQ(hazard.step, 30);
  EXPECT_EQ(hazard.building.growth_mean, 0.2);
  EXPECT_EQ(hazard.building.growth_sd, 0.05);
  EXPECT_EQ(hazard.building.spread_mean, 0.05);
  EXPECT_EQ(hazard.building.spread_sd, 0.005);
  EXPECT_FALSE(hazard.building.initial);
  ASSERT_EQ(hazard.segment.size(), 2u);
  EXPECT_EQ(hazard.segment[0].growth_mean, 0);       // calm
  EXPECT_EQ(hazard.segment[0].spread_mean, 0.05);    // the rest from [hazard]
  EXPECT_EQ(hazard.segment[0].initial, 1);
  EXPECT_EQ(hazard.segment[1].growth_mean, 0.2);     // fire: the building's
  const std::string json = resolved_scenario_json(scenario);
  EXPECT_THAT(json, HasSubstr("\"hazard\":{\"model\":\"linear-spread\",\"step\":30.0,\"kind\":\"fire\""));
  EXPECT_THAT(json, HasSubstr("\"fire\":{\"growth_mean\":0.2,\"growth_sd\":0.05,\"spread_mean\":0.05,"
                              "\"spread_sd\":0.005,\"initial\":\"image\"}"));
}

TEST_F(HazardSection, EveryBadValueIsOneLineNamingItsKey) {
  const std::string linear = "\n[hazard]\nmodel = \"linear-spread\"\n";
  EXPECT_THAT(error("\n[hazard]\nmodel = \"flood\"\n"), HasSubstr("(hazard.model)"));
  EXPECT_THAT(error(linear), HasSubstr("step"));
  EXPECT_THAT(error(linear + "step = -1\n"), HasSubstr("(hazard.step): must be a positive number of seconds"));
  EXPECT_THAT(error(linear + "step = 10\nkind = \"gas\"\n"), HasSubstr("(hazard.kind)"));
  EXPECT_THAT(error(linear + "step = 10\ngrowth_sd = -0.1\n"),
              HasSubstr("(hazard.growth_sd): must be between 0 and 1000"));
  EXPECT_THAT(error(linear + "step = 10\nspread_sd = 1e121\n"), // the fuzzer's overflow (tests/fuzz/corpus)
              HasSubstr("(hazard.spread_sd): must be between 0 and 1000"));
  EXPECT_THAT(error(linear + "step = 10\ngrowth_mean = -1001\n"),
              HasSubstr("(hazard.growth_mean): must be between -1000 and 1000"));
  EXPECT_THAT(error(linear + "step = 10\nspread_mean = nan\n"), HasSubstr("(hazard.spread_mean): must be finite"));
  EXPECT_THAT(error(linear + "step = 10\ninitial = 6\n"), HasSubstr("(hazard.initial)"));
  EXPECT_THAT(error(linear + "step = 10\nrate = 1\n"), HasSubstr("hazard.rate"));
  EXPECT_THAT(error("\n[hazard]\nstep = 10\n"), HasSubstr("hazard.step")); // static: no other key
  EXPECT_THAT(error(linear + "step = 10\n[[hazard.segments]]\nsegment = \"cellar\"\n"),
              HasSubstr("(hazard.segments[0].segment): no [[segments]] table is named 'cellar'"));
  EXPECT_THAT(error(linear + "step = 10\n[[hazard.segments]]\nsegment = \"calm\"\n[[hazard.segments]]\nsegment = "
                             "\"calm\"\n"),
              HasSubstr("(hazard.segments[1].segment): segment 'calm' has its hazard parameters set twice"));
  EXPECT_THAT(error(linear + "step = 10\n[[hazard.segments]]\nsegment = \"calm\"\nstep = 3\n"),
              HasSubstr("hazard.segments[0].step"));
}

TEST_F(HazardSection, IgnitionSpreadReadsItsIgnitionsDelaysAndStages) {
  const Scenario listed = read(R"(
[hazard]
model = "ignition-spread"
ignitions = ["b", "d"]
delay = "lognormal"
delay_median = 40
delay_sigma = 0.5
stages = [[0, 2], [30, 4], [90.5, 5]]

[[hazard.segments]]
segment = "fire"
delay_median = 10
)");
  const IgnitionSpreadSpec& ignition = listed.hazard.ignition;
  EXPECT_EQ(listed.hazard.model, HazardModel::ignition_spread);
  EXPECT_EQ(ignition.delay, SpreadDelay::lognormal);
  EXPECT_EQ(ignition.ignitions, (std::vector<VertexIndex>{*listed.graph.find("b"), *listed.graph.find("d")}));
  EXPECT_FALSE(ignition.ignition_segment);
  EXPECT_EQ(ignition.stages, (std::vector<std::pair<double, int>>{{0, 2}, {30, 4}, {90.5, 5}}));
  ASSERT_EQ(ignition.segment.size(), 2u);
  EXPECT_EQ(ignition.segment[0].median, 40); // calm: the building's
  EXPECT_EQ(ignition.segment[1].median, 10); // fire: its own median, the building's sigma
  EXPECT_EQ(ignition.segment[1].sigma, 0.5);
  EXPECT_THAT(resolved_scenario_json(listed),
              HasSubstr("\"hazard\":{\"model\":\"ignition-spread\",\"delay\":\"lognormal\",\"ignitions\":[\"b\",\"d\"],"
                        "\"stages\":[[0.0,2],[30.0,4],[90.5,5]],\"segments\":{\"calm\":{\"delay_median\":40.0,"
                        "\"delay_sigma\":0.5},\"fire\":{\"delay_median\":10.0,\"delay_sigma\":0.5}}}"));

  const Scenario drawn = read("\n[hazard]\nmodel = \"ignition-spread\"\nignition_segment = \"calm\"\nignition_count = 2\nrate = 0.1\n");
  EXPECT_EQ(drawn.hazard.ignition.ignition_segment, 0u);
  EXPECT_EQ(drawn.hazard.ignition.ignition_count, 2u);
  EXPECT_EQ(drawn.hazard.ignition.delay, SpreadDelay::exponential);
  EXPECT_EQ(drawn.hazard.ignition.stages, (std::vector<std::pair<double, int>>{{0, 3}, {60, 4}, {180, 5}}));
  EXPECT_THAT(hazard_description(drawn.hazard),
              HasSubstr("ignition-spread: 2 ignitions drawn per run in segment calm, exponential delays (rate 0.1 /s)"));
}

TEST_F(HazardSection, EveryBadIgnitionSpreadValueIsOneLineNamingItsKey) {
  const std::string ignition = "\n[hazard]\nmodel = \"ignition-spread\"\n";
  const std::string at_b = ignition + "ignitions = [\"b\"]\n";
  EXPECT_THAT(error(ignition + "rate = 1\n"), HasSubstr("give either `ignitions`"));
  EXPECT_THAT(error(at_b + "ignition_segment = \"calm\"\nrate = 1\n"), HasSubstr("not both"));
  EXPECT_THAT(error(at_b), HasSubstr("hazard.rate"));
  EXPECT_THAT(error(at_b + "rate = 0\n"), HasSubstr("(hazard.rate): must be a positive number"));
  EXPECT_THAT(error(at_b + "delay = \"speed\"\nrate = 1\n"), HasSubstr("hazard.spread_speed"));
  EXPECT_THAT(error(at_b + "delay = \"speed\"\nspread_speed = 1\nrate = 1\n"), HasSubstr("hazard.rate")); // not its key
  EXPECT_THAT(error(at_b + "delay = \"gamma\"\nrate = 1\n"), HasSubstr("(hazard.delay)"));
  EXPECT_THAT(error(ignition + "ignitions = [\"z\"]\nrate = 1\n"), HasSubstr("hazard.ignitions"));
  EXPECT_THAT(error(ignition + "ignition_segment = \"cellar\"\nrate = 1\n"),
              HasSubstr("(hazard.ignition_segment): no [[segments]] table is named 'cellar'"));
  EXPECT_THAT(error(ignition + "ignition_segment = \"fire\"\nignition_count = 2\nrate = 1\n"),
              HasSubstr("(hazard.ignition_count)")); // the fire segment has one vertex
  EXPECT_THAT(error(at_b + "rate = 1\nstages = [[5, 3]]\n"), HasSubstr("the first stage starts at 0 s"));
  EXPECT_THAT(error(at_b + "rate = 1\nstages = [[0, 3], [0, 4]]\n"), HasSubstr("the stages' times must increase"));
  EXPECT_THAT(error(at_b + "rate = 1\nstages = [[0, 6]]\n"), HasSubstr("level 6 is outside 1..5"));
  EXPECT_THAT(error(at_b + "rate = 1\nstages = [3]\n"), HasSubstr("each stage is [seconds since ignition, level]"));
  EXPECT_THAT(error(at_b + "rate = 1\nstep = 5\n"), HasSubstr("hazard.step")); // linear-spread's keys are unknown
  EXPECT_THAT(error(at_b + "rate = 1\n[[hazard.segments]]\nsegment = \"calm\"\ngrowth_mean = 1\n"),
              HasSubstr("hazard.segments[0].growth_mean"));
}

} // namespace
} // namespace hazsim
