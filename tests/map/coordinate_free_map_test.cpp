// A map of ids and links only (like the Hollinger office graphs): its lengths count arcs, reports
// say so, a length metric is refused with the reason, and a missing exit names the `exits` key.

#include "hazsim/engine/mission.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

constexpr const char* kBareMap = R"({"directed": false, "nodes": [{"id": "s"}, {"id": "a"}, {"id": "b"},
 {"id": "e", "exit": true}, {"id": "d"}],
 "links": [{"source": "s", "target": "a"}, {"source": "a", "target": "e"}, {"source": "s", "target": "b"},
           {"source": "b", "target": "e"}, {"source": "s", "target": "d"}]})";

class CoordinateFreeMap : public ::testing::Test {
protected:
  testing::SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::string scenario(const std::string& metric) const {
    testing::write_text(inputs.dir / "bare.json", kBareMap);
    std::string text = inputs.scenario_text("\n[[planners]]\nname = \"shortest-path\"\nmetric = \"" + metric +
                                            "\"\nmodalities = [\"no-sensor\"]\n");
    return text.replace(text.find("diamond.json"), std::string("diamond.json").size(), "bare.json");
  }
};

TEST_F(CoordinateFreeMap, LengthsAndTimesCountArcs) {
  const auto loaded = load_experiment(inputs.write_scenario(scenario("hops")), inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  EXPECT_TRUE(experiment.graph().lengths_are_arcs());
  EXPECT_EQ(length_unit(experiment.scenario()), "arcs");
  EXPECT_EQ(time_unit(experiment.scenario()), "arcs");
  std::vector<TraceEntry> trace;
  const MissionRecord record = replay_mission(experiment, registry, 0, 0, &trace);
  EXPECT_EQ(record.path_length, record.steps); // every arc counts 1
  EXPECT_THAT(format_trace(experiment, trace), HasSubstr("(1.00 arcs)"));
  // The diamond with coordinates is in metres.
  const auto measured = load_experiment(inputs.write_scenario(inputs.scenario_text(), "m.toml"), inputs.files, registry);
  EXPECT_EQ(length_unit(measured->experiment->scenario()), "m");
  EXPECT_EQ(time_unit(measured->experiment->scenario()), "s");
}

TEST_F(CoordinateFreeMap, ALengthMetricIsRefusedWithTheReason) {
  try {
    load_experiment(inputs.write_scenario(scenario("length")), inputs.files, registry);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("(planners[0].metric): \"length\" needs link lengths, but the map has none"));
    EXPECT_THAT(error.what(), HasSubstr("use \"hops\""));
  }
}

} // namespace
} // namespace hazsim
