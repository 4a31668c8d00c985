#pragma once
//! \file mission_stepper.hpp
//! One mission, stepped from decision to decision. next_decision() processes the mission's events
//! (observe, depart, arrive, the danger drawn on entry, …) until the team must choose where to go,
//! and returns the question; choose() answers it. simulate_mission (mission.hpp) is exactly this
//! loop with a planner answering, so a mission stepped by hand — by hazsim's Python environment —
//! and the sweep's mission are the same computation, event for event and draw for draw.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/mission_closures.hpp"
#include "hazsim/engine/mission_observation_simulator.hpp"
#include "hazsim/engine/mission_trajectory.hpp"

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

struct Cell;
class ObservationModel;

class MissionStepper {
public:
  //! Prepares run `world.run` of `cell` (the team's beliefs, the start event). Nothing is observed
  //! until the first next_decision(). With `trace`, every event is appended to it.
  MissionStepper(const Experiment& experiment, std::size_t cell, const World& world, MissionWorkspace& workspace,
                 std::vector<TraceEntry>* trace = nullptr);
  // The pending query points into the stepper (its random stream, its observation simulator).
  MissionStepper(const MissionStepper&) = delete;
  MissionStepper& operator=(const MissionStepper&) = delete;

  //! What a planner is told when the mission starts (Planner::begin_mission).
  const MissionStart& start() const { return start_; }

  //! Runs the mission's events until the team must choose its next vertex, and returns that
  //! question (valid until choose()); nullptr once the mission has ended. Calling it again before
  //! choose() returns the same question.
  const PlanningQuery* next_decision();
  //! Answers the pending question: an out-neighbour of its `current`, or kNoVertex when there is no
  //! way to an exit (the mission ends "stranded"). Another vertex is a PlannerError naming the
  //! cell's planner. `explanation` (Planner::explain) is kept in the trace.
  void choose(VertexIndex next, std::optional<DecisionExplanation> explanation = std::nullopt);

  bool finished() const { return finished_; }
  const MissionRecord& record() const { return record_; }
  MissionOutcome outcome() const { return {record_.end, record_.steps, record_.final_vertex}; }
  //! Where the team is (its last vertex entered, or the start).
  VertexIndex current() const { return current_; }
  //! The danger drawn on the last entry into a vertex (−1 before the first).
  int last_danger() const { return last_danger_; }
  //! The vertices the last observation observed for the first time (or, under an evolving hazard,
  //! again after they changed), in the order observed.
  const std::vector<VertexIndex>& last_observed() const { return last_observed_; }

  //! "planner 'label' (name)", for messages about the cell's planner.
  std::string planner_description() const;

private:
  void initialise_beliefs();
  void set_belief(VertexIndex v, const DangerPmf& belief);
  //! Appends an entry to the trace and returns it for its structured data; nullptr when not tracing.
  TraceEntry* log(const Event& event, std::string detail);
  std::string describe_candidates(const DecisionExplanation& explanation) const;
  //! A PlannerError when the explanation names an index that is not a vertex.
  void check_explanation(const DecisionExplanation& explanation) const;
  void handle(const Event& event);
  void finish(const Event& event, MissionEnd end);
  void observe(const Event& event);
  const std::vector<VertexIndex>& within_range(VertexIndex from);
  //! Whether the cell's modality senses a vertex it observes (not no-sensor, and not a modality that
  //! knows the whole map from the start).
  bool senses() const;
  void observe_vertex(VertexIndex w);
  std::string describe_observation(const TraceObservation& observation) const;
  void replan(const Event& event);
  void depart(const Event& event);
  void arrive(const Event& event);
  void check_survival(const Event& event);
  void change_hazard(const Event& event);
  void apply_closure(const Event& event);
  //! The team's sensing reaches w at `time`: it learns whether w is closed, and observes it.
  void sense(VertexIndex w, double time);
  //! The vertex the team walked to closed on its way (docs/semantics.md §3.8).
  void turn_back(const Event& event);
  //! The pool image vertex v shows now.
  std::uint32_t shown(VertexIndex v) const;
  //! Lists v among the vertices whose ŝ changed since the last query, once.
  void note_changed(VertexIndex v);

  const Experiment& experiment_;
  const Graph& graph_;
  const ObservationModel& model_;
  const Cell& cell_;
  const PlannerSpec& spec_;
  const World& world_;
  const bool dynamic_hazard_; // the world's images change during the mission
  MissionWorkspace& work_;
  std::vector<TraceEntry>* trace_;
  const std::string modality_name_; // what the planner's queries point to
  const MissionObservationSimulator simulator_;
  const std::optional<KnownHazard> known_hazard_;      // when the scenario says the team knows the model
  const std::optional<MissionTrajectory> trajectory_; // the oracle's, under a hazard that changes
  const MissionStart start_;
  MissionClosures closures_;
  bool returning_ = false; // the team is walking back from a vertex it found closed
  MissionRecord record_;
  VertexIndex current_ = 0;
  std::uint64_t belief_revision_ = 0;
  double start_survival_ = std::numeric_limits<double>::quiet_NaN(); // PlanningQuery::start_survival
  bool queried_ = false; // the planner has been asked once in this mission
  bool finished_ = false;
  int last_danger_ = -1;
  std::vector<VertexIndex> last_observed_;
  std::vector<TraceObservation> observations_; // of the current observe event, only when tracing
  // The question being asked, between next_decision() and choose().
  std::optional<Event> pending_event_;
  std::optional<RandomStream> pending_random_;
  std::optional<PlanningQuery> pending_query_;
};

} // namespace hazsim
