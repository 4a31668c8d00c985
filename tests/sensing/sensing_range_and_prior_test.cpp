// The scenario keys `sensing_range` and `prior` on the small diamond (s → a → e, s → b → e,
// s → d), with beliefs computed by hand: what the team believes about every vertex when its
// planner is first asked, for several ranges and priors.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/results/mission_trace_json.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

// Records the beliefs it is shown at its first call of each mission, then plans as risk-aware.
class RecordingPlanner final : public Planner {
public:
  explicit RecordingPlanner(std::shared_ptr<std::vector<DangerPmf>> seen) : seen_(std::move(seen)) {}
  void begin_mission(const MissionStart& start) override {
    first_ = true;
    inner_.begin_mission(start);
  }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    if (first_) {
      seen_->assign(query.beliefs.begin(), query.beliefs.end());
      first_ = false;
    }
    return inner_.next_vertex(query);
  }

private:
  std::shared_ptr<std::vector<DangerPmf>> seen_;
  RiskAwarePlanner inner_;
  bool first_ = true;
};

class SensingRangeAndPrior : public ::testing::Test {
protected:
  SmallInputs inputs;
  std::shared_ptr<std::vector<DangerPmf>> seen = std::make_shared<std::vector<DangerPmf>>();
  PlannerRegistry registry = [this] {
    PlannerRegistry r = PlannerRegistry::with_builtins();
    r.add("recording", "risk-aware, recording its first beliefs", {},
          [seen = seen](const PlannerParameters&) { return std::make_unique<RecordingPlanner>(seen); });
    return r;
  }();
  LikelihoodMatrix vision = testing::small_vision_cache().likelihood.mean;

  std::unique_ptr<LoadedExperiment> load(const std::string& keys) {
    const std::string planners = "\n[[planners]]\nname = \"recording\"\nmodalities = [\"vision\"]\n";
    return load_experiment(inputs.write_scenario(inputs.scenario_text(planners, keys + "\nimages = \"fixed\"")),
                           inputs.files, registry);
  }

  // The beliefs the planner saw at the start of run 0.
  std::vector<DangerPmf> first_beliefs(const Experiment& experiment) {
    (void)replay_mission(experiment, registry, 0, 0);
    return *seen;
  }

  // p(d | y_V) ∝ l_V(y_V | d) · prior(d), by hand.
  DangerPmf by_hand(int y, const DangerPmf& prior) const {
    DangerPmf pmf{};
    double total = 0;
    for (int d = 1; d <= kDangerLevels; ++d) {
      pmf[static_cast<std::size_t>(d - 1)] = vision(y, d) * prior[static_cast<std::size_t>(d - 1)];
      total += pmf[static_cast<std::size_t>(d - 1)];
    }
    for (double& p : pmf) {
      p /= total;
    }
    return pmf;
  }

  int vision_of(const Experiment& experiment, const char* id) const {
    const VertexIndex v = *experiment.graph().find(id);
    return experiment.observations().image(experiment.fixed_images()[v]).vision;
  }
};

void expect_near(const DangerPmf& actual, const DangerPmf& expected, const char* what) {
  for (std::size_t d = 0; d < actual.size(); ++d) {
    EXPECT_NEAR(actual[d], expected[d], 1e-12) << what << ", level " << d + 1;
  }
}

constexpr DangerPmf kUniform{0.2, 0.2, 0.2, 0.2, 0.2};

TEST_F(SensingRangeAndPrior, RangeOneObservesTheOutNeighboursOnly) {
  const auto loaded = load("");
  const Experiment& experiment = *loaded->experiment;
  EXPECT_EQ(experiment.scenario().sensing_range, 1u);
  const std::vector<DangerPmf> beliefs = first_beliefs(experiment);
  const Graph& graph = experiment.graph();
  for (const char* id : {"a", "b", "d"}) {
    expect_near(beliefs[*graph.find(id)], by_hand(vision_of(experiment, id), kUniform), id);
  }
  expect_near(beliefs[*graph.find("e")], kUniform, "e, two arcs away: still the prior");
  expect_near(beliefs[*graph.find("s")], kUniform, "s, where the team stands, is never observed");
}

TEST_F(SensingRangeAndPrior, RangeTwoAlsoObservesTheVerticesTwoArcsAway) {
  const auto loaded = load("sensing_range = 2");
  const Experiment& experiment = *loaded->experiment;
  const std::vector<DangerPmf> beliefs = first_beliefs(experiment);
  const Graph& graph = experiment.graph();
  for (const char* id : {"a", "b", "d", "e"}) {
    expect_near(beliefs[*graph.find(id)], by_hand(vision_of(experiment, id), kUniform), id);
  }
}

TEST_F(SensingRangeAndPrior, AGivenPriorIsTheBeliefOfTheUnobservedAndTheFusionPrior) {
  const auto loaded = load("prior = [1, 2, 3, 2, 2]"); // normalised: 0.1, 0.2, 0.3, 0.2, 0.2
  const Experiment& experiment = *loaded->experiment;
  const DangerPmf prior{0.1, 0.2, 0.3, 0.2, 0.2};
  expect_near(experiment.scenario().fusion.prior, prior, "resolved prior");
  const std::vector<DangerPmf> beliefs = first_beliefs(experiment);
  const Graph& graph = experiment.graph();
  expect_near(beliefs[*graph.find("e")], prior, "e, unobserved");
  expect_near(beliefs[*graph.find("a")], by_hand(vision_of(experiment, "a"), prior), "a, observed");
}

TEST_F(SensingRangeAndPrior, TheTestMeanPriorIsTheMeanVotePmfOfTheTestImages) {
  const auto loaded = load("prior = \"test-mean\"");
  // The small dataset's test images 0..3 have votes (15,0,0,0,0), (10,5,0,0,0), (0,0,3,4,8), (0,3,3,3,6).
  const DangerPmf mean{(1.0 + 10.0 / 15) / 4, (5.0 / 15 + 3.0 / 15) / 4, (3.0 / 15 + 3.0 / 15) / 4,
                       (4.0 / 15 + 3.0 / 15) / 4, (8.0 / 15 + 6.0 / 15) / 4};
  expect_near(loaded->experiment->scenario().fusion.prior, mean, "test-mean");
  const std::vector<DangerPmf> beliefs = first_beliefs(*loaded->experiment);
  expect_near(beliefs[*loaded->experiment->graph().find("e")], mean, "e, unobserved");
}

TEST_F(SensingRangeAndPrior, TheResultsRecordTheRangeAndThePrior) {
  const auto loaded = load("sensing_range = 3\nprior = \"test-mean\"");
  const std::string resolved = resolved_scenario_json(loaded->experiment->scenario());
  EXPECT_THAT(resolved, HasSubstr("\"sensing_range\":3"));
  EXPECT_THAT(resolved, HasSubstr("\"prior\":\"test-mean\""));
  std::vector<TraceEntry> trace;
  const MissionRecord record = replay_mission(*loaded->experiment, registry, 0, 0, &trace);
  const std::string json = mission_trace_json(*loaded->experiment, 0, 0, record, trace);
  EXPECT_THAT(json, HasSubstr("\"sensing_range\": 3"));
  EXPECT_THAT(json, HasSubstr("\"prior\": \"test-mean\""));
}

TEST_F(SensingRangeAndPrior, BadValuesAreRefusedAtTheirLine) {
  const auto error_of = [&](const std::string& keys) {
    try {
      load(keys);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("sensing_range = 0"), HasSubstr("(sensing_range): 0 is out of range 1..1000000"));
  EXPECT_THAT(error_of("sensing_range = 1.5"), HasSubstr("(sensing_range): must be an integer"));
  EXPECT_THAT(error_of("prior = \"flat\""), HasSubstr("(prior): must be \"uniform\", \"test-mean\" or \"train+val\""));
  EXPECT_THAT(error_of("prior = [1, 2, 3]"), HasSubstr("(prior): an array prior needs five numbers p1..p5, not 3"));
  EXPECT_THAT(error_of("prior = [1, 0, 3, 2, 2]"), HasSubstr("(prior): every p_d must be positive"));
  EXPECT_THAT(error_of("prior = 3"), HasSubstr("(prior): must be \"uniform\""));
}

} // namespace
} // namespace hazsim
