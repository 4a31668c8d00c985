// Missions in a building whose vertices, exits and links close (docs/semantics.md §3.8): a closed
// vertex is never entered and a closed link never set out on after it closes, whatever the planner
// and modality; the team learns of a closure by seeing it, being told, or finding it shut on
// arrival (then it turns back); a mission every way out of has closed ends "trapped". The closure
// times are re-derived here from the scenario and the run's hazard timeline alone.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/mission_stepper.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "exit_reachability.hpp"
#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

constexpr double kNever = std::numeric_limits<double>::infinity();

std::size_t cell_of(const Experiment& experiment, const std::string& planner, const std::string& modality, int tau) {
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    const Cell& cell = experiment.cells()[c];
    if (experiment.scenario().planners[cell.planner].label == planner && cell.modality.name() == modality &&
        cell.tau == tau) {
      return c;
    }
  }
  throw std::logic_error("no such cell: " + planner + "/" + modality);
}

std::unique_ptr<LoadedExperiment> load(const SmallInputs& inputs, const std::string& text,
                                       const PlannerRegistry& registry) {
  return load_experiment(inputs.write_scenario(text), inputs.files, registry, {.runs = 60});
}

// The diamond (sim_fixtures.hpp) with one closure: `what` (e.g. `exit = "e"`) at `at` seconds.
std::unique_ptr<LoadedExperiment> diamond_closing(const SmallInputs& inputs, const std::string& what, double at,
                                                  const PlannerRegistry& registry) {
  return load(inputs,
              inputs.scenario_text(SmallInputs::kPlanners, fmt::format("\n[[hazard.closures]]\n{}\nat = {}\n", what, at)),
              registry);
}

TEST(ClosureMission, EveryMissionIsTrappedWhenTheOnlyExitClosesAtTheStart) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = diamond_closing(inputs, R"(exit = "e")", 0, registry);
  const Experiment& experiment = *loaded->experiment;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    for (std::uint64_t run = 0; run < 40; ++run) {
      const MissionRecord record = replay_mission(experiment, registry, cell, run);
      EXPECT_EQ(record.end, MissionEnd::trapped) << experiment.cell_name(cell) << " run " << run;
      EXPECT_EQ(record.steps, 0u);
      EXPECT_EQ(experiment.graph().vertex(record.final_vertex).id, "s");
    }
  }
}

// The diamond's two ways out are s–a–e and s–b–e, equally short: shortest-path takes a, the lower
// index. Vertex a closes at 1 s, while the team walks the √2 s arc to it.
TEST(ClosureMission, TheTeamTurnsBackFromAVertexThatClosedOnItsWayAndGoesAroundIt) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = diamond_closing(inputs, R"(vertex = "a")", 1.0, registry);
  const Experiment& experiment = *loaded->experiment;
  const Graph& graph = experiment.graph();
  const VertexIndex a = *graph.find("a"), b = *graph.find("b"), s = *graph.find("s");
  std::vector<TraceEntry> trace;
  const MissionRecord record =
      replay_mission(experiment, registry, cell_of(experiment, "shortest-path", "no-sensor", 4), 0, &trace);
  std::vector<std::pair<EventKind, VertexIndex>> team;
  for (const TraceEntry& entry : trace) {
    if (entry.event.kind == EventKind::arrive || entry.event.kind == EventKind::survival_check) {
      team.emplace_back(entry.event.kind, entry.event.vertex);
    }
    if (entry.event.kind == EventKind::arrive && entry.event.vertex == a) {
      EXPECT_DOUBLE_EQ(entry.event.time, std::sqrt(2.0));
      EXPECT_THAT(entry.detail, HasSubstr("finds a closed; turns back to s"));
    }
    if (entry.event.kind == EventKind::survival_check && entry.event.vertex == s) {
      EXPECT_DOUBLE_EQ(entry.event.time, 2 * std::sqrt(2.0)); // it enters s again, meeting its danger
    }
  }
  ASSERT_GE(team.size(), 4u);
  EXPECT_EQ(team[0], std::pair(EventKind::arrive, a));
  EXPECT_EQ(team[1], std::pair(EventKind::arrive, s)); // no survival check at a: it never entered
  EXPECT_EQ(team[2], std::pair(EventKind::survival_check, s));
  EXPECT_EQ(team[3], std::pair(EventKind::arrive, b));
  EXPECT_GE(record.steps, 3u); // there, back, and on to b
}

TEST(ClosureMission, APlannerThatChoosesAKnownClosureBreaksItsContract) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = diamond_closing(inputs, R"(vertex = "a")", 0, registry);
  const Experiment& experiment = *loaded->experiment;
  World world;
  sample_world(experiment, 0, world);
  MissionWorkspace workspace;
  MissionStepper stepper(experiment, cell_of(experiment, "risk-aware", "vision", 2), world, workspace);
  const PlanningQuery* query = stepper.next_decision();
  ASSERT_NE(query, nullptr);
  const VertexIndex a = *experiment.graph().find("a");
  ASSERT_EQ(query->closed.size(), experiment.graph().vertex_count());
  EXPECT_EQ(query->closed[a], 1); // seen from s at the start
  try {
    stepper.choose(a);
    FAIL() << "choosing a closed vertex was accepted";
  } catch (const PlannerError& error) {
    EXPECT_THAT(error.what(), HasSubstr("returned vertex 'a', which the team knows is closed"));
  }
}

// On the grid, a vertex far from the start closes at 0: a told closure is in the first query, an
// untold one is not (the team has not seen it).
TEST(ClosureMission, ATeamIsToldOfAToldClosureAtOnceAndOfNoOtherUntilItSeesIt) {
  SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  for (const bool told : {true, false}) {
    const std::string closures = fmt::format(R"(
[[hazard.closures]]
vertex = "v0"
at = 0
told = {}
)",
                                             told);
    const auto loaded = load(inputs, fire_grid_scenario(inputs, std::string(SmallInputs::kPlanners) + closures), registry);
    const Experiment& experiment = *loaded->experiment;
    World world;
    sample_world(experiment, 0, world);
    MissionWorkspace workspace;
    MissionStepper stepper(experiment, cell_of(experiment, "risk-aware", "vision", 3), world, workspace);
    const PlanningQuery* query = stepper.next_decision();
    ASSERT_NE(query, nullptr);
    ASSERT_FALSE(query->closed.empty());
    EXPECT_EQ(query->closed[*experiment.graph().find("v0")], told ? 1 : 0) << "told = " << told;
  }
}

// When each closure of `spec` happens in `world`, from the scenario and the run's level changes:
// at its time, or when its vertex (a link: either end) is first at its level or above.
std::vector<double> expected_closure_times(const Experiment& experiment, const World& world) {
  const auto first_at_or_above = [&](VertexIndex v, int level) {
    if (experiment.observations().image(world.image(v)).mode >= level) {
      return 0.0;
    }
    for (const HazardChange& change : world.hazard.changes) {
      if (change.vertex == v && change.level >= level) {
        return change.time;
      }
    }
    return kNever;
  };
  std::vector<double> times;
  for (const ClosureSpec& closure : experiment.scenario().hazard.closures) {
    if (closure.at) {
      times.push_back(*closure.at);
    } else {
      double time = first_at_or_above(closure.vertex, *closure.level);
      if (closure.target == ClosureTarget::link) {
        time = std::min(time, first_at_or_above(closure.other, *closure.level));
      }
      times.push_back(time);
    }
  }
  return times;
}

// What is open at time t: whether some exit is reachable from v.
bool exit_reachable(const Graph& graph, VertexIndex from, const std::vector<double>& vertex_closes,
                    const std::vector<double>& arc_closes, double t) {
  return testing::exit_reachable_along(
      graph, from, [&](ArcIndex a) { return arc_closes[a] > t && vertex_closes[graph.arc(a).target] > t; });
}

// The property of the issue: over 10⁴ runs of a fire that spreads from a random vertex, closures
// whose times are random (level thresholds the fire reaches when it reaches them, and one fixed
// time), under four planners and modalities: no entry into a vertex and no departure along a link
// at or after its closure; a turn back exactly where the team arrived at a closed vertex; "trapped"
// exactly when no exit could be reached any more; and the timeline's closures as re-derived.
TEST(ClosureMission, NoClosureIsEverCrossedAfterItClosesOverTenThousandRandomRuns) {
  SmallInputs inputs{SmallInputs::kEveryLevel};
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  // Ids chosen from the grid's structure: around the centre, where every mission starts.
  std::string text = fire_grid_scenario(inputs, "");
  const GridSpec grid{12, 12, 1.0};
  const VertexIndex c = grid_centre(grid);
  const auto id = [](VertexIndex v) { return fmt::format("\"v{}\"", v); };
  text += fmt::format(R"(
[[planners]]
name = "risk-aware"
modalities = ["VL-2", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "forecast"
modalities = ["oracle"]

[hazard]
model = "ignition-spread"
ignition_segment = "fire"
rate = 0.3
stages = [[0, 3], [4, 4], [12, 5]]

[[hazard.closures]]
vertex = {}
level = 4

[[hazard.closures]]
vertex = {}
level = 3

[[hazard.closures]]
link = [{}, {}]
level = 4

[[hazard.closures]]
link = [{}, {}]
at = 3.0
told = true
)",
                      id(c - 1), id(c + 12), id(c), id(c + 1), id(c - 12), id(c - 24));
  const Graph grid_graph = grid_map(grid); // kept: a temporary's exits() would dangle in the loop
  for (const VertexIndex exit : grid_graph.exits()) {
    text += fmt::format("\n[[hazard.closures]]\nexit = {}\nlevel = 4\n", id(exit));
  }
  text.replace(text.find("runs = 150"), 10, "runs = 10000");
  text.replace(text.find("taus = [2, 3, 4]"), 16, "taus = [3]");
  const auto loaded = load(inputs, text, registry);
  const Experiment& experiment = *loaded->experiment;
  const Graph& graph = experiment.graph();
  const auto& closures = experiment.scenario().hazard.closures;
  std::size_t closed_in_mission = 0, turned_back = 0, trapped = 0, missions = 0;
  for (std::uint64_t run = 0; run < 10000; ++run) {
    World world;
    sample_world(experiment, run, world);
    const std::vector<double> times = expected_closure_times(experiment, world);
    std::vector<double> happened;
    for (const ClosureEvent& event : world.hazard.closures) {
      EXPECT_EQ(event.time, times[event.closure]) << "run " << run << ", closure " << event.closure;
      happened.push_back(event.time);
    }
    EXPECT_EQ(happened.size(), static_cast<std::size_t>(std::count_if(times.begin(), times.end(),
                                                                       [](double t) { return t != kNever; })));
    EXPECT_TRUE(std::is_sorted(happened.begin(), happened.end()));
    std::vector<double> vertex_closes(graph.vertex_count(), kNever), arc_closes(graph.arc_count(), kNever);
    for (std::size_t k = 0; k < closures.size(); ++k) {
      if (closures[k].target != ClosureTarget::link) {
        vertex_closes[closures[k].vertex] = std::min(vertex_closes[closures[k].vertex], times[k]);
      } else {
        for (const auto& [from, to] : {std::pair{closures[k].vertex, closures[k].other},
                                       std::pair{closures[k].other, closures[k].vertex}}) {
          arc_closes[*graph.find_arc(from, to)] = times[k];
        }
      }
    }
    for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
      std::vector<TraceEntry> trace;
      const MissionRecord record = replay_mission(experiment, registry, cell, run, &trace);
      ++missions;
      closed_in_mission += static_cast<std::size_t>(
          std::count_if(happened.begin(), happened.end(), [&](double t) { return t <= record.time; }));
      bool turning = false;
      for (const TraceEntry& entry : trace) {
        const Event& event = entry.event;
        const auto where = [&] { return fmt::format("{} run {} t={}", experiment.cell_name(cell), run, event.time); };
        if (event.kind == EventKind::survival_check) {
          EXPECT_LT(event.time, vertex_closes[event.vertex]) << "entered closed " << graph.vertex(event.vertex).id
                                                             << ", " << where();
        } else if (event.kind == EventKind::depart) {
          EXPECT_LT(event.time, arc_closes[event.arc]) << "set out on a closed link, " << where();
          EXPECT_LT(event.time, vertex_closes[graph.arc(event.arc).target]) << "set out for a closed vertex, " << where();
        } else if (event.kind == EventKind::arrive) {
          const bool shut = event.time >= vertex_closes[event.vertex];
          EXPECT_EQ(shut, entry.detail.find("finds") == 0) << entry.detail << ", " << where();
          turned_back += shut ? 1 : 0;
          turning = shut;
        } else if (entry.decision) {
          EXPECT_TRUE(exit_reachable(graph, event.vertex, vertex_closes, arc_closes, event.time))
              << "a decision where the team was trapped, " << where();
        }
      }
      if (record.end == MissionEnd::trapped) {
        ++trapped;
        EXPECT_TRUE(turning || !exit_reachable(graph, record.final_vertex, vertex_closes, arc_closes, record.time))
            << "trapped with a way out, " << experiment.cell_name(cell) << " run " << run;
      }
    }
  }
  // The property is not vacuous: closures happened during missions, teams turned back, some were trapped.
  EXPECT_GT(closed_in_mission, missions);
  EXPECT_GT(turned_back, 0u);
  EXPECT_GT(trapped, 0u);
  RecordProperty("missions", static_cast<int>(missions));
  RecordProperty("closures_during_missions", static_cast<int>(closed_in_mission));
  RecordProperty("turned_back", static_cast<int>(turned_back));
  RecordProperty("trapped", static_cast<int>(trapped));
}

} // namespace
} // namespace hazsim
