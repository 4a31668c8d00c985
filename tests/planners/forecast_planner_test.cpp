// The forecast planner and its model (hazard_forecast.hpp, docs/semantics.md §3.9): the closed
// forms of the predicted survival against a Monte Carlo of the same model, the ignition forecast
// worked by hand, the oracle's trajectory against the run's timeline, and forecast = risk-aware,
// decision for decision, wherever there is nothing to forecast.

#include "hazsim/engine/mission_trajectory.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/forecast_planner.hpp"
#include "hazsim/planners/hazard_forecast.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

using testing::expect_second_planner_as_first;
using testing::SmallInputs;

// A path a – b – c of 10 m links (an exit at c), every vertex in one segment.
Graph path_graph() {
  GraphBuilder builder("path", false);
  for (const char* id : {"a", "b", "c"}) {
    Vertex vertex;
    vertex.id = id;
    builder.add_vertex(vertex, "vertex");
  }
  builder.add_link("a", "b", 10.0, "link");
  builder.add_link("b", "c", 10.0, "link");
  builder.set_exit("c", true, "exit");
  return std::move(builder).build();
}

struct ForecastQuery {
  const Graph& graph;
  std::vector<DangerPmf> beliefs;
  std::vector<double> survival;
  std::vector<double> observed_at;
  RandomStream random{1, RandomPurpose::test, 0};
  int tau;
  ForecastQuery(const Graph& g, std::vector<DangerPmf> b, std::vector<double> at, int t)
      : graph(g), beliefs(std::move(b)), observed_at(std::move(at)), tau(t) {
    for (const DangerPmf& pmf : beliefs) {
      survival.push_back(survival_probability(pmf, tau));
    }
  }
  PlanningQuery query() {
    PlanningQuery q{graph, 0, beliefs, survival, 1, tau, graph.exits(), 0, random};
    q.observed_at = observed_at;
    return q;
  }
};

TEST(HazardForecast, LinearSpreadSurvivalIsTheClosedFormOfItsModelByMonteCarlo) {
  const Graph graph = path_graph();
  HazardSpec spec;
  spec.model = HazardModel::linear_spread;
  spec.step = 5;
  spec.segment.assign(1, LinearSpreadParameters{0.3, 0.1, 0.02, 0.005, std::nullopt});
  const std::vector<std::uint32_t> segment(3, 0);
  const HazardForecast forecast(KnownHazard{spec, segment}, graph);
  const DangerPmf belief{0.1, 0.4, 0.3, 0.2, 0.0};
  ForecastQuery q(graph, {belief, belief, belief}, {2.0, 0.0, 0.0}, 3);
  const PlanningQuery query = q.query();
  // Vertex a, observed at 2 s, has neighbour b: m = 0.3 + 0.02 · 0.3 per step; σ = 0.1 per step.
  const double m = 0.3 + 0.02 * 0.3, sigma = 0.1;
  RandomStream random(5, RandomPurpose::test, 1);
  for (const double arrival : {4.0, 7.0, 23.0, 61.0}) {
    const double steps = std::floor(arrival / 5) - std::floor(2.0 / 5);
    constexpr int kSamples = 200000;
    int survived = 0;
    for (int i = 0; i < kSamples; ++i) {
      const double u = random.uniform();
      int d = 1;
      for (double cdf = belief[0]; u >= cdf && d < kDangerLevels; cdf += belief[static_cast<std::size_t>(d++)]) {
      }
      const double z = d + random.uniform() - 0.5 + steps * (m + sigma * random.normal());
      survived += z < q.tau + 0.5 ? 1 : 0;
    }
    const double expected = static_cast<double>(survived) / kSamples;
    const double predicted = forecast.survival(query, 0, arrival);
    EXPECT_NEAR(predicted, expected, 4 * std::sqrt(expected * (1 - expected) / kSamples) + 1e-4)
        << "arrival " << arrival;
  }
  // Before the next hazard step nothing has grown: the prediction is ŝ itself.
  EXPECT_DOUBLE_EQ(forecast.survival(query, 0, 4.9), survival_probability(belief, 3));
}

// The fire from a, on the path a – b – c with exponential delays of rate r: b ignites at
// T_b ~ Exp(r), c at T_c ~ Erlang(2, r). The forecast samples 40,000 fires.
TEST(HazardForecast, IgnitionSpreadFollowsTheSampledFiresConditionedOnWhatWasSeen) {
  const Graph graph = path_graph();
  HazardSpec spec;
  spec.model = HazardModel::ignition_spread;
  spec.ignition.delay = SpreadDelay::exponential;
  spec.ignition.building.rate = 0.05;
  spec.ignition.segment.assign(1, spec.ignition.building);
  spec.ignition.ignitions = {0};
  spec.ignition.stages = {{0.0, 3}, {60.0, 4}, {180.0, 5}};
  const std::vector<std::uint32_t> segment(3, 0);
  HazardForecast forecast(KnownHazard{spec, segment}, graph);
  constexpr int kFires = 40000;
  forecast.sample_fires(17, kFires);
  // a burns (seen at level 3 at 0 s); b was seen calm (level 1) at 10 s; c never observed, prior.
  const DangerPmf burning{0, 0, 1, 0, 0}, calm{1, 0, 0, 0, 0}, prior{0.2, 0.2, 0.2, 0.2, 0.2};
  ForecastQuery q(graph, {burning, calm, prior}, {0.0, 10.0, kNeverObserved}, 2);
  const PlanningQuery query = q.query();
  const double r = 0.05;
  const auto close_to = [](double expected) {
    return ::testing::DoubleNear(expected, 4 * std::sqrt(expected * (1 - expected) / kFires) + 1e-9);
  };
  // b, calm at 10 s, survives τ = 2 at 40 s unless it ignites in between: P(T_b > 40 | T_b > 10) = e^{−30r}.
  EXPECT_THAT(forecast.survival(query, 1, 40.0), close_to(std::exp(-30 * r)));
  // c, never seen: its prior's levels 1 and 2 survive unless it burns by then, P(T_c > 40) =
  // e^{−40r}(1 + 40r); levels 3 to 5 never survive τ = 2.
  EXPECT_THAT(forecast.survival(query, 2, 40.0), close_to(0.4 * std::exp(-40 * r) * (1 + 40 * r)));
  // a itself: burning from 0 s, level 3 until 60 s, 4 from then on.
  q.tau = 3;
  q.survival = {1.0, 1.0, 0.6};
  const PlanningQuery at_three = q.query();
  EXPECT_EQ(forecast.survival(at_three, 0, 59.0), 1.0);
  EXPECT_EQ(forecast.survival(at_three, 0, 60.0), 0.0);
  // Seen at level 3 at 100 s, a cannot have burnt since 0 s (it would show 4): no sample agrees,
  // and the forecast falls back on every sample (level 4 at 110 s).
  ForecastQuery late(graph, {burning, calm, prior}, {100.0, 10.0, kNeverObserved}, 3);
  EXPECT_EQ(forecast.survival(late.query(), 0, 110.0), 0.0);
}

// The oracle's trajectory: at any time, the survival of the image the run's timeline shows then.
TEST(MissionTrajectory, IsTheRunsTimeline) {
  SmallInputs inputs{SmallInputs::kEveryLevel};
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  for (const char* hazard : {SmallInputs::kSpreadingHazard, SmallInputs::kIgnitionHazard}) {
    const auto loaded = load_experiment(inputs.write_scenario(inputs.scenario_text(SmallInputs::kPlanners, hazard)),
                                        inputs.files, registry, {.runs = 60});
    const Experiment& experiment = *loaded->experiment;
    std::size_t changes = 0;
    for (std::uint64_t run = 0; run < 20; ++run) {
      World world;
      sample_world(experiment, run, world);
      const MissionTrajectory trajectory(experiment, world, 3);
      changes += world.hazard.changes.size();
      for (VertexIndex v = 0; v < experiment.graph().vertex_count(); ++v) {
        for (double t = 0; t < 8; t += 0.25) {
          std::uint32_t image = world.image(v);
          for (const HazardChange& change : world.hazard.changes) {
            image = change.time <= t && change.vertex == v ? change.image : image;
          }
          EXPECT_EQ(trajectory.survival(v, t),
                    survival_probability(experiment.observations().image(image).truth, 3))
              << "run " << run << " vertex " << v << " t " << t;
        }
      }
    }
    EXPECT_GT(changes, 0u);
  }
}

// With nothing to forecast — the static hazard, or an evolving one the team is not told — the
// forecast planner decides as risk-aware, mission for mission.
TEST(ForecastPlanner, IsRiskAwareWhereThereIsNothingToForecast) {
  SmallInputs inputs{SmallInputs::kEveryLevel};
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const std::string planners = R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "VL-2", "oracle"]

[[planners]]
name = "forecast"
modalities = ["no-sensor", "vision", "VL-2", "oracle"]
)";
  for (const std::string& hazard : {std::string(), std::string(SmallInputs::kSpreadingHazard)}) {
    const auto loaded = load_experiment(inputs.write_scenario(inputs.scenario_text(planners, hazard)), inputs.files,
                                        registry, {.runs = 60});
    // Under the oracle of an evolving hazard forecast knows the future: compared without it.
    const std::size_t compared = hazard.empty()
                                     ? expect_second_planner_as_first(*loaded->experiment, registry)
                                     : expect_second_planner_as_first(*loaded->experiment, registry, "VL-2") +
                                           expect_second_planner_as_first(*loaded->experiment, registry, "vision");
    EXPECT_GT(compared, 0u);
  }
}

// Told the model, the forecast planner plans on predicted survivals: it decides otherwise than
// risk-aware in some missions (the comparison above is not vacuous), and every mission keeps the
// contract of the engine (no PlannerError).
TEST(ForecastPlanner, ToldTheModelItDecidesOnForecasts) {
  SmallInputs inputs{SmallInputs::kEveryLevel};
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const std::string planners = R"(
[[planners]]
name = "risk-aware"
modalities = ["vision", "VL-2", "oracle"]

[[planners]]
name = "forecast"
modalities = ["vision", "VL-2", "oracle"]
)";
  const auto loaded = load_experiment(
      inputs.write_scenario(inputs.scenario_text(planners, std::string(SmallInputs::kSpreadingHazard) + "known = true\n")),
      inputs.files, registry, {.runs = 60});
  const Experiment& experiment = *loaded->experiment;
  const std::size_t half = experiment.cells().size() / 2;
  std::size_t differ = 0;
  for (std::size_t cell = 0; cell < half; ++cell) {
    for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
      differ += replay_mission(experiment, registry, cell, run) == replay_mission(experiment, registry, half + cell, run)
                    ? 0
                    : 1;
    }
  }
  EXPECT_GT(differ, 0u);
}

} // namespace
} // namespace hazsim
