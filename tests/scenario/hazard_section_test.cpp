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
  EXPECT_THAT(error(linear + "step = 10\ngrowth_sd = -0.1\n"), HasSubstr("(hazard.growth_sd): must be ≥ 0"));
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

} // namespace
} // namespace hazsim
