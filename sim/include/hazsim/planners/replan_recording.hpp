#pragma once
//! \file replan_recording.hpp
//! A planner's calls, recorded from real missions and posed again to other planners: how `hazsim
//! bench replan` compares the from-scratch and the incremental search on the same questions.
//!
//! RecordingPlanner wraps the planner a mission uses and passes every call through, keeping what
//! the query held that a replay needs: where the team was, the step, the belief revision, τ, and
//! the beliefs that changed since the previous call (of any mission, so that a long sequence on a
//! large map stays small: a call costs its changes, not |V|). replay_calls() rebuilds each query in
//! order from those changes and asks another planner, timing only what a mission would pay (the
//! planner calls and the belief updates before them).

#include "hazsim/planners/planner.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

//! One vertex whose belief changed before a call.
struct RecordedBeliefChange {
  VertexIndex vertex = kNoVertex;
  double survival = 0;
  DangerPmf belief{};
};

//! One recorded planner call.
struct RecordedCall {
  bool starts_mission = false;  //!< begin_mission came right before it
  VertexIndex mission_start = kNoVertex; //!< the mission's start (what begin_mission was told)
  int tau = 0;
  VertexIndex current = kNoVertex;
  std::uint64_t step = 0;
  std::uint64_t belief_revision = 0;
  std::uint64_t random_key = 0; //!< the call's index: keys its planner stream in a replay
  std::size_t changes_end = 0;  //!< changes [end of the previous call's, this) come before it
  VertexIndex answer = kNoVertex; //!< what the recorded planner answered
  //! At a mission's first call only (NaN and empty elsewhere: "not said"): the query's
  //! start_survival, and its set_since_start as [set_begin, set_end) of ReplanRecording::set_since_start().
  double start_survival = std::numeric_limits<double>::quiet_NaN();
  std::size_t set_begin = 0;
  std::size_t set_end = 0;
};

//! A sequence of calls on one map.
class ReplanRecording {
public:
  ReplanRecording(std::size_t vertex_count, std::span<const VertexIndex> exits);

  //! Appends one call (RecordingPlanner does this).
  void record(const PlanningQuery& query, VertexIndex answer, bool starts_mission, VertexIndex mission_start);

  std::size_t vertex_count() const { return last_survival_.size(); }
  const std::vector<VertexIndex>& exits() const { return exits_; }
  const std::vector<RecordedCall>& calls() const { return calls_; }
  const std::vector<RecordedBeliefChange>& changes() const { return changes_; }
  const std::vector<VertexIndex>& set_since_start() const { return set_since_start_; }
  //! Missions recorded (calls that start one).
  std::size_t missions() const { return missions_; }

private:
  std::vector<VertexIndex> exits_;
  std::vector<RecordedCall> calls_;
  std::vector<RecordedBeliefChange> changes_;
  std::vector<VertexIndex> set_since_start_;
  std::vector<double> last_survival_; // what the previous call saw (NaN before the first: all change)
  std::vector<DangerPmf> last_belief_;
  std::size_t missions_ = 0;
};

//! Passes every call to `inner` and records it into `recording`.
class RecordingPlanner final : public Planner {
public:
  RecordingPlanner(Planner& inner, ReplanRecording& recording) : inner_(inner), recording_(recording) {}
  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;
  std::optional<DecisionExplanation> explain(const PlanningQuery& query) const override {
    return inner_.explain(query);
  }

private:
  Planner& inner_;
  ReplanRecording& recording_;
  bool starts_mission_ = false;
  VertexIndex mission_start_ = kNoVertex;
};

//! What a replay gives: every answer, in call order, and the time it took.
struct ReplayOutcome {
  std::vector<VertexIndex> answers;
  //! CPU time of this thread (its CPU clock: what other processes do on the machine does not
  //! count) in the planner calls and the belief updates before them.
  double seconds = 0;
  //! Of that, the calls that start a mission (begin_mission and the first next_vertex), each
  //! timed alone, less the cost of reading the clock twice (measured before the replay).
  double start_seconds = 0;
  std::size_t starts = 0; //!< calls that start a mission
};


//! Poses the first `limit` recorded calls (all by default) again to `planner`, in order, with the
//! beliefs rebuilt from the recorded changes and begin_mission where a mission started. `seed` keys
//! the planner's random streams (per call). `graph` must be the recorded map.
ReplayOutcome replay_calls(const ReplanRecording& recording, const Graph& graph, Planner& planner, std::uint64_t seed,
                           std::size_t limit = static_cast<std::size_t>(-1));

} // namespace hazsim
