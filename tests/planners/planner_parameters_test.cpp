// A planner's parameters declared once (planners/planner_parameters.hpp, ParameterSet): the
// declarations carry the Settings' defaults, make the Settings from checked values, and are the
// one range check, both for a scenario's values and for Settings made in code.

#include "hazsim/planners/planner_parameters.hpp"
#include "hazsim/planners/pomcp_planner.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

enum class Colour { red, green };
const EnumText<Colour> kColourWords{{Colour::red, "red"}, {Colour::green, "green"}};

struct Settings {
  double rate = 0.5;
  std::uint32_t rounds = 3;
  bool verbose = false;
  Colour colour = Colour::green;
};

const ParameterSet<Settings>& declared() {
  static const ParameterSet<Settings> set = ParameterSet<Settings>()
                                                .number("rate", &Settings::rate, ParameterRange::open(0, 1), "a rate")
                                                .integer("rounds", &Settings::rounds, ParameterRange::closed(1, 9), "rounds")
                                                .flag("verbose", &Settings::verbose, "say more")
                                                .choice("colour", &Settings::colour, kColourWords, "a colour");
  return set;
}

TEST(ParameterSet, DeclaresEachParameterOnceWithTheSettingsDefaults) {
  const std::vector<ParameterSpec>& specs = declared().specs();
  ASSERT_EQ(specs.size(), 4u);
  EXPECT_EQ(specs[0].name, "rate");
  EXPECT_EQ(std::get<double>(specs[0].default_value), 0.5);
  EXPECT_EQ(specs[0].range_text(), "(0, 1)");
  EXPECT_EQ(std::get<std::int64_t>(specs[1].default_value), 3);
  EXPECT_EQ(specs[1].range_text(), "1..9"); // integers are written as their span
  EXPECT_EQ(specs[3].type, ParameterType::text);
  EXPECT_EQ(std::get<std::string>(specs[3].default_value), "green");
  EXPECT_EQ(specs[3].choices, (std::vector<std::string>{"red", "green"}));
}

TEST(ParameterSet, MakesTheSettingsFromCheckedValues) {
  PlannerParameters given;
  given.set("rate", 0.25);
  given.set("colour", std::string("red"));
  const PlannerParameters resolved = resolve_parameters(declared().specs(), given, "example");
  const Settings settings = declared().settings(resolved);
  EXPECT_EQ(settings.rate, 0.25);
  EXPECT_EQ(settings.rounds, 3u);
  EXPECT_FALSE(settings.verbose);
  EXPECT_EQ(settings.colour, Colour::red);
  PlannerParameters out_of_range;
  out_of_range.set("rounds", std::int64_t{10});
  EXPECT_THROW(resolve_parameters(declared().specs(), out_of_range, "example"), PlannerParameterError);
}

TEST(ParameterSet, IsTheOneRangeCheckOfSettingsMadeInCode) {
  EXPECT_FALSE(declared().refusal(Settings{}));
  Settings bad;
  bad.rate = 1.0;
  ASSERT_TRUE(declared().refusal(bad));
  EXPECT_THAT(*declared().refusal(bad), HasSubstr("rate: "));
  EXPECT_THROW(declared().require(bad, "example"), std::invalid_argument);
  // The built-in planners construct through the same declarations: pomcp's limit on simulations
  // is the registry's.
  PomcpPlanner::Settings pomcp;
  pomcp.simulations = 10000001;
  EXPECT_THROW(PomcpPlanner{pomcp}, std::invalid_argument);
  pomcp.simulations = 10000000;
  EXPECT_NO_THROW(PomcpPlanner{pomcp});
  EXPECT_THROW(RiskAwarePlanner(1.0), std::invalid_argument);
}

} // namespace
} // namespace hazsim
