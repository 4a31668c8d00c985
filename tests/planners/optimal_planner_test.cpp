// The `optimal` planner (planners/optimal_planner.hpp) follows the policy whose value `hazsim
// solve` computes: in a sweep its success equals the solved value within sampling error, under the
// oracle it is the risk-aware planner run by run, it explains each decision with the candidates'
// exact values, and it says in one error when a map is beyond its state limit. The planner
// contract's clauses on random beliefs do not apply to it (its queries must be those of its model),
// so the clauses are checked here on real missions: every answer is an out-neighbour (a mission
// refuses any other), and its answers depend on the query alone (the same records after another
// sweep, with planners that served other cells first).

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/planners/optimal_planner.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/solve/mission_solver.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

// The diamond (s → a → e, s → b → e, a dead end s → d) with the start and the dead end calm and
// every other vertex any of the four test images.
std::string scenario(std::uint64_t runs, const std::string& planners) {
  return fmt::format(R"(name = "optimal-diamond"
seed = 5
runs = {}
taus = [2, 3]
start = "s"
step_cap = 8

[map]
file = "diamond.json"

[[segments]]
name = "calm"
vertices = ["s", "d"]
scenes = ["Calm/Room_1"]

[[segments]]
name = "mixed"
vertices = "remaining"
scenes = ["Calm/Room_1", "Fire/Hall_2"]
{})",
                     runs, planners);
}

class OptimalPlannerTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> load(std::uint64_t runs, const std::string& planners) {
    return load_experiment(inputs.write_scenario(scenario(runs, planners)), inputs.files, registry);
  }
};

// 10⁵ runs per cell: the simulated success of the policy is its solved value, within 3 standard
// errors, for every modality it solves by dynamic programming.
TEST_F(OptimalPlannerTest, SimulatedSuccessIsTheSolvedValue) {
  const auto loaded = load(100'000, R"(
[[planners]]
name = "optimal"
modalities = ["no-sensor", "vision", "VL-1", "full-knowledge"]
)");
  const Experiment& experiment = *loaded->experiment;
  const SweepOutcome outcome = run_sweep(experiment, registry);
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    const Cell& c = experiment.cells()[cell];
    const double solved = solve_mission(experiment, c.modality, c.tau).success;
    const auto runs = static_cast<double>(outcome.totals[cell].runs);
    const double rate = static_cast<double>(outcome.totals[cell].successes) / runs;
    const double se = std::sqrt(std::max(solved * (1 - solved), 1e-4) / runs);
    EXPECT_NEAR(rate, solved, 3 * se) << experiment.cell_name(cell);
  }
}

// Under the oracle the safest path is optimal, and `optimal` is risk-aware: the same records.
TEST_F(OptimalPlannerTest, UnderTheOracleItIsRiskAwareRunByRun) {
  const auto loaded = load(300, R"(
[[planners]]
name = "optimal"
modalities = ["oracle"]

[[planners]]
name = "risk-aware"
modalities = ["oracle"]
)");
  const Experiment& experiment = *loaded->experiment;
  const std::size_t cells = experiment.cells().size();
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    for (std::size_t cell = 0; cell < cells / 2; ++cell) {
      EXPECT_EQ(replay_mission(experiment, registry, cell, run), replay_mission(experiment, registry, cell + cells / 2, run))
          << experiment.cell_name(cell) << ", run " << run;
    }
  }
  const SolveResult oracle = solve_mission(experiment, *parse_modality("oracle"), 3);
  EXPECT_GT(oracle.success, 0.0);
}

// Each decision is explained by every survivable candidate's exact value, and the choice has the
// highest.
TEST_F(OptimalPlannerTest, ExplainsEachDecisionWithTheCandidatesValues) {
  const auto loaded = load(20, R"(
[[planners]]
name = "optimal"
modalities = ["vision"]
)");
  const Experiment& experiment = *loaded->experiment;
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    std::vector<TraceEntry> trace;
    replay_mission(experiment, registry, 0, run, &trace);
    bool first = true;
    for (const TraceEntry& entry : trace) {
      if (!entry.decision || !entry.decision->explanation) {
        continue;
      }
      const DecisionExplanation& explanation = *entry.decision->explanation;
      ASSERT_FALSE(explanation.candidates.empty());
      double best = 0, chosen = -1;
      for (const DecisionCandidate& candidate : explanation.candidates) {
        ASSERT_TRUE(candidate.value.has_value());
        best = std::max(best, *candidate.value);
        chosen = candidate.vertex == explanation.chosen ? *candidate.value : chosen;
      }
      EXPECT_NEAR(chosen, best, 1e-12);
      EXPECT_LE(best, 1.0);
      first = false;
    }
    EXPECT_FALSE(first) << "run " << run << " made no decision";
  }
}

// A planner instance serves every cell of a sweep's thread in turn: its answers are the same as
// those of a fresh instance for each cell (two sweeps, one thread, agree with per-cell replays).
TEST_F(OptimalPlannerTest, AnswersDependOnTheQueryAloneAcrossCells) {
  const auto loaded = load(200, R"(
[[planners]]
name = "optimal"
modalities = ["no-sensor", "vision", "L-1", "oracle"]
)");
  const Experiment& experiment = *loaded->experiment;
  World world;
  MissionWorkspace workspace;
  const auto shared = registry.create("optimal", PlannerParameters{});
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    sample_world(experiment, run, world);
    for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
      EXPECT_EQ(simulate_mission(experiment, cell, world, *shared, workspace),
                replay_mission(experiment, registry, cell, run))
          << experiment.cell_name(cell) << ", run " << run;
    }
  }
}

// With model = "beliefs" it plans in the team's belief model: every belief a mission forms is one
// of that model's outcomes (else the sweep would fail), and with no sensor it is the fewest arcs.
TEST_F(OptimalPlannerTest, FollowsTheBeliefModelInMissions) {
  const auto loaded = load(400, R"(
[[planners]]
name = "optimal"
model = "beliefs"
modalities = ["no-sensor", "vision", "L-1", "VL-1"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
)");
  const Experiment& experiment = *loaded->experiment;
  const SweepOutcome outcome = run_sweep(experiment, registry);
  const std::size_t cells = experiment.cells().size();
  EXPECT_EQ(outcome.totals[0].successes, outcome.totals[cells - 2].successes); // no-sensor τ = 2 = shortest path
  for (std::uint64_t run = 0; run < 50; ++run) {
    EXPECT_EQ(replay_mission(experiment, registry, 0, run).steps, replay_mission(experiment, registry, cells - 2, run).steps);
  }
}

TEST_F(OptimalPlannerTest, RefusesBeyondItsStateLimitAndWithoutItsModel) {
  const auto loaded = load(10, R"(
[[planners]]
name = "optimal"
max_states = 2
modalities = ["vision"]
)");
  try {
    run_sweep(*loaded->experiment, registry);
    FAIL() << "two information states solved a mission";
  } catch (const PlannerError& error) {
    EXPECT_THAT(error.what(), HasSubstr("optimal: more than 2 information states"));
  }
  OptimalPlanner planner(OptimalPlanner::Settings{});
  const Graph& graph = loaded->experiment->graph();
  EXPECT_THROW(planner.begin_mission(MissionStart{graph, 0, 2, graph.exits()}), PlannerError);
}

} // namespace
} // namespace hazsim
