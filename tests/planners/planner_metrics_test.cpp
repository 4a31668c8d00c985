// Planners' per-run metrics: declared at registration (names checked), copied into the scenario's
// planner specs, reported after end_mission, zero when not reported, refused when not finite.

#include "hazsim/planners/planner_metrics.hpp"

#include "hazsim/engine/metric_row.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "metered_planner.hpp"
#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

PlannerFactory walker() {
  return [](const PlannerParameters&) { return std::make_unique<testing::MeteredPlanner>(); };
}

TEST(MetricNames, AreLowercaseIdentifiers) {
  for (const char* good : {"decisions", "a", "x2", "close_calls", "z_9_"}) {
    EXPECT_EQ(metric_name_refusal(good), std::nullopt) << good;
  }
  for (const char* bad : {"", "Decisions", "2x", "_x", "a-b", "a b", "a.b", "é", "a,b"}) {
    EXPECT_NE(metric_name_refusal(bad), std::nullopt) << bad;
  }
}

TEST(MetricNames, AreCheckedAtRegistration) {
  PlannerRegistry registry;
  const auto add = [&](const std::string& name, std::vector<MetricSpec> metrics) {
    registry.add(name, "walks", {}, walker(), {}, std::move(metrics));
  };
  try {
    add("bad", {{"Calls", "upper case"}});
    ADD_FAILURE() << "an upper-case metric name was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), HasSubstr("planner 'bad': metric name 'Calls' does not start with a lowercase letter"));
  }
  EXPECT_THROW(add("dashed", {{"close-calls", ""}}), std::invalid_argument);
  EXPECT_THROW(add("empty", {{"", ""}}), std::invalid_argument);
  try {
    add("twice", {{"calls", "one"}, {"draws", ""}, {"calls", "again"}});
    ADD_FAILURE() << "a metric declared twice was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), HasSubstr("planner 'twice' declares metric 'calls' twice"));
  }
  EXPECT_FALSE(registry.contains("bad") || registry.contains("twice")) << "a refused planner is not registered";
  add("good", {{"calls", "next_vertex calls"}, {"draws", "sum of draws"}});
  ASSERT_EQ(registry.info("good").metrics.size(), 2u);
  EXPECT_EQ(registry.info("good").metrics[1].name, "draws");
  EXPECT_EQ(registry.info("good").metrics[1].doc, "sum of draws");
}

TEST(PlannerMetrics, APlannerRegisteredWithoutThemHasNone) {
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  registry.add("plain", "walks", {}, walker()); // the registration of every plug-in before metrics
  EXPECT_TRUE(registry.info("plain").metrics.empty());
  EXPECT_TRUE(registry.info("risk-aware").metrics.empty());
  EXPECT_TRUE(registry.info("shortest-path").metrics.empty());
  ASSERT_EQ(registry.info("hindsight").metrics.size(), 2u);
  EXPECT_EQ(registry.info("hindsight").metrics[0].name, "decisions");
  EXPECT_EQ(registry.info("hindsight").metrics[1].name, "contested");
}

class MissionMetrics : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::unique_ptr<LoadedExperiment> load(const std::string& planners) {
    return load_experiment(inputs.write_scenario(inputs.scenario_text(planners)), inputs.files, registry);
  }
};

TEST_F(MissionMetrics, TheScenarioCarriesThemAndTheRowPlacesThem) {
  testing::register_metered_planner(registry);
  const auto loaded = load(std::string(SmallInputs::kPlanners) + testing::kMeteredPlanner);
  const Experiment& experiment = *loaded->experiment;
  const auto& planners = experiment.scenario().planners;
  ASSERT_EQ(planners.size(), 3u);
  EXPECT_TRUE(planners[0].metrics.empty());
  ASSERT_EQ(planners[2].metrics.size(), 3u);
  EXPECT_EQ(planners[2].metrics[2].name, "steps_told");
  // 6 risk-aware modalities and 1 shortest-path × 2 τ come first, without metrics; then 2 × 2 metered cells.
  const MetricRow row = MetricRow::of(experiment);
  ASSERT_EQ(experiment.cells().size(), 18u);
  EXPECT_EQ(row.width(), 12u);
  EXPECT_EQ(row.count(0), 0u);
  EXPECT_EQ(row.offset[14], 0u);
  EXPECT_EQ(row.count(14), 3u);
  EXPECT_EQ(row.offset[17], 9u);
  EXPECT_EQ(MetricRow::of(*load(SmallInputs::kPlanners)->experiment).width(), 0u);
}

TEST_F(MissionMetrics, AreReportedAfterEndMission) {
  testing::register_metered_planner(registry);
  const auto loaded = load(testing::kMeteredPlanner);
  const Experiment& experiment = *loaded->experiment;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    for (std::uint64_t run = 0; run < 10; ++run) {
      std::vector<double> metrics;
      const MissionRecord record = replay_mission(experiment, registry, cell, run, nullptr, &metrics);
      ASSERT_EQ(metrics.size(), 3u);
      EXPECT_EQ(metrics[0], record.replans);
      EXPECT_GT(metrics[1], 0.0);
      EXPECT_EQ(metrics[2], record.steps) << "report_metrics is called after end_mission";
    }
  }
  std::vector<double> none{7.0};
  const auto plain = load(SmallInputs::kPlanners);
  replay_mission(*plain->experiment, registry, 0, 0, nullptr, &none);
  EXPECT_TRUE(none.empty()) << "a planner without metrics reports none";
}

// Declares a metric and never reports it; or reports NaN.
class SilentPlanner final : public Planner {
public:
  explicit SilentPlanner(bool nan) : nan_(nan) {}
  VertexIndex next_vertex(const PlanningQuery& query) override {
    return query.graph.arc(query.graph.out_arcs(query.current).front()).target;
  }
  void report_metrics(std::span<double> values) const override {
    if (nan_) {
      values[1] = std::nan("");
    }
  }

private:
  bool nan_;
};

TEST_F(MissionMetrics, AreZeroWhenNotReportedAndMustBeFinite) {
  for (const bool nan : {false, true}) {
    registry.add(nan ? "nan" : "silent", "first neighbour", {},
                 [nan](const PlannerParameters&) { return std::make_unique<SilentPlanner>(nan); }, {},
                 {{"first", ""}, {"second", ""}});
  }
  const auto silent = load("\n[[planners]]\nname = \"silent\"\nmodalities = [\"no-sensor\"]\n");
  std::vector<double> metrics;
  replay_mission(*silent->experiment, registry, 0, 3, nullptr, &metrics);
  EXPECT_EQ(metrics, (std::vector<double>{0.0, 0.0}));

  const auto reporting_nan =
      load("\n[[planners]]\nname = \"nan\"\nlabel = \"broken\"\nmodalities = [\"no-sensor\"]\n");
  try {
    replay_mission(*reporting_nan->experiment, registry, 1, 3, nullptr, &metrics);
    ADD_FAILURE() << "a NaN metric was accepted";
  } catch (const PlannerError& error) {
    EXPECT_THAT(error.what(), HasSubstr("planner 'broken' (nan) reported metric 'second' = nan at run 3 (no-sensor, "
                                        "τ=4): metrics must be finite"));
  }
}

} // namespace
} // namespace hazsim
