#include "hazsim/planners/replan_recording.hpp"

#include "hazsim/map/map_generators.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hazsim {
namespace {

// Keeps a copy of everything each query showed it, and answers with the first out-neighbour.
class CapturingPlanner final : public Planner {
public:
  struct Seen {
    VertexIndex current;
    std::uint64_t step, revision;
    int tau;
    std::vector<double> survival;
    std::vector<DangerPmf> beliefs;
    bool after_begin;
  };
  void begin_mission(const MissionStart& start) override {
    (void)start;
    begun_ = true;
  }
  VertexIndex next_vertex(const PlanningQuery& query) override {
    seen.push_back({query.current, query.step, query.belief_revision, query.tau,
                    {query.survival.begin(), query.survival.end()},
                    {query.beliefs.begin(), query.beliefs.end()}, begun_});
    begun_ = false;
    const auto arcs = query.graph.out_arcs(query.current);
    return arcs.empty() ? kNoVertex : query.graph.arc(arcs.front()).target;
  }
  std::vector<Seen> seen;

private:
  bool begun_ = false;
};

// Queries as a mission would pose them: beliefs change at a few vertices between calls.
struct SyntheticMissions {
  Graph graph = grid_map(GridSpec{6, 7, 1.0});
  std::vector<VertexIndex> exits;
  SyntheticMissions() {
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      if (graph.vertex(v).exit) exits.push_back(v);
    }
  }
  template <class Ask> void pose(Planner& planner, Ask&& ask) {
    std::vector<double> survival(graph.vertex_count(), 0.4);
    std::vector<DangerPmf> beliefs(graph.vertex_count(), DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2});
    std::uint64_t revision = 0;
    for (int mission = 0; mission < 5; ++mission) {
      std::fill(survival.begin(), survival.end(), 0.4); // every mission starts from the prior
      std::fill(beliefs.begin(), beliefs.end(), DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2});
      const int tau = 2 + mission % 2;
      planner.begin_mission(MissionStart{graph, static_cast<VertexIndex>(mission), tau, exits});
      ++revision; // the mission's prior is news to whatever ran before
      for (std::uint64_t step = 0; step < 30; ++step) {
        // As a mission: a belief changes (and with it the revision) on most calls, and the first
        // call of a mission counts every vertex as changed.
        std::vector<VertexIndex> changed;
        if (step % 3 != 1) {
          const auto v = static_cast<VertexIndex>((mission * 17 + step * 5) % graph.vertex_count());
          survival[v] = 0.05 + 0.9 * std::fmod(0.37 * static_cast<double>(step + 1), 1.0);
          beliefs[v] = DangerPmf{survival[v], 1 - survival[v], 0, 0, 0};
          changed.push_back(v);
          ++revision;
        }
        RandomStream random(1, RandomPurpose::planner, static_cast<std::uint64_t>(mission), step);
        const PlanningQuery query{graph,    static_cast<VertexIndex>((mission + step) % graph.vertex_count()),
                                  beliefs,  survival,
                                  revision, tau,
                                  exits,    step,
                                  random,   changed,
                                  step == 0};
        ask(planner.next_vertex(query), query);
      }
    }
  }
};

TEST(ReplanRecording, AReplayShowsThePlannerExactlyWhatTheMissionsShowed) {
  SyntheticMissions missions;
  CapturingPlanner original;
  ReplanRecording recording(missions.graph.vertex_count(), missions.exits);
  RecordingPlanner recorder(original, recording);
  missions.pose(recorder, [](VertexIndex, const PlanningQuery&) {});
  ASSERT_EQ(recording.calls().size(), 150u);
  EXPECT_EQ(recording.missions(), 5u);
  // Only what changed is kept: far fewer entries than calls × vertices.
  EXPECT_LT(recording.changes().size(), 150u * missions.graph.vertex_count() / 4);

  CapturingPlanner replayed;
  const ReplayOutcome outcome = replay_calls(recording, missions.graph, replayed, 1);
  ASSERT_EQ(replayed.seen.size(), original.seen.size());
  for (std::size_t i = 0; i < original.seen.size(); ++i) {
    const auto& a = original.seen[i];
    const auto& b = replayed.seen[i];
    ASSERT_EQ(a.current, b.current) << "call " << i;
    ASSERT_EQ(a.step, b.step) << "call " << i;
    ASSERT_EQ(a.revision, b.revision) << "call " << i;
    ASSERT_EQ(a.tau, b.tau) << "call " << i;
    ASSERT_EQ(a.after_begin, b.after_begin) << "call " << i;
    ASSERT_EQ(a.survival, b.survival) << "call " << i;
    ASSERT_EQ(a.beliefs, b.beliefs) << "call " << i;
    EXPECT_EQ(outcome.answers[i], recording.calls()[i].answer);
  }
}

TEST(ReplanRecording, ARiskAwarePlannerAnswersAReplayAsItAnsweredTheMissions) {
  SyntheticMissions missions;
  RiskAwarePlanner planner;
  ReplanRecording recording(missions.graph.vertex_count(), missions.exits);
  RecordingPlanner recorder(planner, recording);
  std::vector<VertexIndex> answers;
  missions.pose(recorder, [&](VertexIndex answer, const PlanningQuery&) { answers.push_back(answer); });
  RiskAwarePlanner fresh;
  const ReplayOutcome outcome = replay_calls(recording, missions.graph, fresh, 1);
  EXPECT_EQ(outcome.answers, answers);
  // The incremental planner starts each mission from the last one's search (a warm start); a full
  // search per replan must answer the same.
  RiskAwarePlanner full(RiskAwarePlanner::kDefaultEpsilon, SearchMode::full);
  EXPECT_EQ(replay_calls(recording, missions.graph, full, 1).answers, answers);
  // A prefix replays the first calls only.
  EXPECT_EQ(replay_calls(recording, missions.graph, fresh, 1, 10).answers.size(), 10u);
}

TEST(ReplanRecording, RefusesAnotherMap) {
  SyntheticMissions missions;
  ReplanRecording recording(missions.graph.vertex_count(), missions.exits);
  RiskAwarePlanner planner;
  const Graph other = grid_map(GridSpec{3, 3, 1.0});
  EXPECT_THROW(replay_calls(recording, other, planner, 1), std::invalid_argument);
}

} // namespace
} // namespace hazsim
