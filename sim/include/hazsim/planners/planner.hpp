#pragma once
//! \file planner.hpp
//! The planner interface (after OMPL: one small class behind a base interface, found by name in
//! planner_registry.hpp). At every vertex the mission asks its planner for the next vertex, given
//! what the team believes; the planner never sees the true danger. See docs/writing-a-planner.md.

#include "hazsim/core/danger.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/hazard/hazard_spec.hpp"
#include "hazsim/planners/observation_simulator.hpp"

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! The observation time of a vertex the team has never observed (PlanningQuery::observed_at).
inline constexpr double kNeverObserved = -std::numeric_limits<double>::infinity();

//! The hazard model, when the scenario says the team knows it (`known = true` in `[hazard]`): its
//! parameter distributions, never a run's draws (docs/semantics.md §3.9).
struct KnownHazard {
  const HazardSpec& spec;
  //! Each vertex's scenario segment: the index into spec.segment and spec.ignition.segment.
  std::span<const std::uint32_t> segment_of_vertex;
};

//! The whole future of the run's hazard, as an oracle knows it: what each vertex will be like at
//! any time of the mission. Given to planners only under the oracle modality of a scenario whose
//! hazard evolves or whose exits close (the headroom of forecasting).
class HazardTrajectory {
public:
  virtual ~HazardTrajectory() = default;
  //! ŝ of entering v at `time`: the survival under τ of the image v shows then.
  virtual double survival(VertexIndex v, double time) const = 0;
  //! When v closes (a vertex or exit closure), or +∞ if it never does in this run.
  virtual double vertex_closes_at(VertexIndex v) const = 0;
  //! When arc a's link closes, or +∞ if it never does in this run.
  virtual double arc_closes_at(ArcIndex a) const = 0;
};

//! What a planner is told when a mission starts. The fields after `exits` describe the cell and
//! run; a caller that does not know them (a replay, a test) leaves the defaults.
struct MissionStart {
  const Graph& graph;
  VertexIndex start;
  int tau;                              //!< the tolerated danger level τ
  std::span<const VertexIndex> exits;   //!< increasing index order
  std::string_view modality = {};       //!< the cell's modality, e.g. "VL-10" (docs/semantics.md §3.3)
  std::uint64_t run = 0;                //!< the run index: the same world in every cell
  std::uint32_t sensing_range = 1;      //!< the team observes every vertex within this many arcs
  DangerPmf prior{0.2, 0.2, 0.2, 0.2, 0.2}; //!< p(d): the belief about a vertex not yet observed
  std::uint64_t step_cap = 0;           //!< arcs the mission may walk (0: not said)
  //! What the planner may simulate of the team's sensing (observation_simulator.hpp); valid for
  //! the mission; null when the caller has none.
  const ObservationSimulator* observations = nullptr;
  double speed = 0;                     //!< the team's walking speed (length units per second; 0: not said)
  const KnownHazard* hazard = nullptr;  //!< the hazard model when the team knows it, else null
  //! The static world: each vertex's danger is drawn once per run, so re-entering a vertex the
  //! team survived is safe; false: a fresh draw at every entry (the scenario key `world`).
  bool danger_drawn_once = false;
};

//! Everything a planner may look at when it chooses the next vertex.
struct PlanningQuery {
  const Graph& graph;
  VertexIndex current;                  //!< where the team is
  std::span<const DangerPmf> beliefs;   //!< b_j for every vertex (uniform where nothing is known)
  std::span<const double> survival;     //!< ŝ_j = Σ_{d≤τ} b_j(d) for every vertex
  std::uint64_t belief_revision;        //!< changes whenever some belief changes (a cache key)
  int tau;
  std::span<const VertexIndex> exits;
  std::uint64_t step;                   //!< arcs walked so far in this mission
  RandomStream& random;                 //!< the planner's own stream, keyed by (run, step)
  //! The vertices whose ŝ changed since the previous query of this mission, each once, in the
  //! order they were observed; empty when nothing changed. Meaningful only when !all_changed.
  std::span<const VertexIndex> changed = {};
  //! Every vertex counts as changed: the first query of a mission, a query after a closure became
  //! known, or a caller that does not track changes (the default, so a planner that relies on
  //! `changed` stays correct for such callers).
  bool all_changed = true;
  //! 1 where the team has observed the vertex (every vertex under full-knowledge and oracle),
  //! else 0; empty when the caller does not say.
  std::span<const std::uint8_t> observed = {};
  std::string_view modality = {};       //!< as in MissionStart
  std::uint64_t run = 0;                //!< as in MissionStart
  std::uint32_t sensing_range = 1;      //!< as in MissionStart
  DangerPmf prior{0.2, 0.2, 0.2, 0.2, 0.2}; //!< as in MissionStart
  //! Arcs the team may still walk before the mission ends at the step cap (the step cap minus
  //! `step`); 0 with step_cap 0 in MissionStart means "not said".
  std::uint64_t arcs_left = 0;
  const ObservationSimulator* observations = nullptr; //!< as in MissionStart
  // Time (docs/semantics.md §3.7–3.9); a caller that does not say leaves the defaults.
  double time = 0;                      //!< seconds since the mission started
  double speed = 0;                     //!< as in MissionStart
  //! When the team last observed each vertex (kNeverObserved if it has not; 0 for every vertex under
  //! full-knowledge and oracle at the start); empty when the caller does not say. Under an evolving
  //! hazard a vertex may have changed since.
  std::span<const double> observed_at = {};
  //! 1 where the team knows the vertex is closed (it cannot be entered), per vertex; and per arc
  //! (graph arc index), 1 where it knows the arc's link is closed. Empty when nothing is known closed.
  //! Choosing a known-closed vertex or arc is a PlannerError.
  std::span<const std::uint8_t> closed = {};
  std::span<const std::uint8_t> closed_arcs = {};
  //! A closure became known since the previous query (then `all_changed` is true as well).
  bool closures_changed = false;
  const KnownHazard* hazard = nullptr;  //!< as in MissionStart
  //! The oracle's knowledge of the run's future; null for every other modality.
  const HazardTrajectory* trajectory = nullptr;
  //! The ŝ every vertex had when the mission began, when that was one value for all (no sensor's
  //! prior before any observation); NaN otherwise, or when the caller does not say. With it,
  //! `set_since_start` lists every vertex whose ŝ has been set since the mission began (a
  //! superset of those that changed, maybe with repeats): every other vertex still holds
  //! start_survival. A planner may then compare this mission with an earlier one in time
  //! proportional to what the two saw, not to the map.
  double start_survival = std::numeric_limits<double>::quiet_NaN();
  std::span<const VertexIndex> set_since_start = {};
};

//! How a mission ended (the values are those of results.h5).
enum class MissionEnd : std::uint8_t {
  exit = 0,     //!< reached an exit alive: success
  hazard = 1,   //!< killed by the danger at the final vertex
  step_cap = 2, //!< walked the step cap without getting out (a looping planner)
  stranded = 3, //!< the planner saw no way to an exit
  trapped = 4,  //!< every way to an exit had closed
};

//! What the planner is told when its mission has ended.
struct MissionOutcome {
  MissionEnd end = MissionEnd::exit;
  std::uint64_t steps = 0;              //!< arcs walked
  VertexIndex final_vertex = kNoVertex; //!< the exit, the deadly vertex, or where it stopped
};

//! One successor a planner weighed: what entering it costs, and the cost of the best way from it to
//! an exit (cost, arcs) and which exit that is.
struct DecisionCandidate {
  VertexIndex vertex = kNoVertex;
  double entry_weight = 0;   //!< the cost of the step to it (risk-aware: −log clamp(ŝ, ε, 1))
  double cost_to_exit = 0;   //!< the least cost from it to an exit
  std::uint32_t arcs = 0;    //!< arcs of that path, the step to it included
  VertexIndex exit = kNoVertex; //!< the exit that path ends at
  //! For a planner that solves exactly (`optimal`): the optimal success through this candidate,
  //! given everything known; then entry_weight = −log P(survive entering it), cost_to_exit =
  //! −log of the success after it, and `arcs` and `exit` are not said (0, kNoVertex).
  std::optional<double> value;
};

//! Why a planner chose what it chose, for traces (planners that search the cheapest path to an
//! exit explain themselves this way; others need not).
struct DecisionExplanation {
  std::vector<DecisionCandidate> candidates; //!< the out-neighbours that reach an exit, increasing index
  VertexIndex chosen = kNoVertex;
  //! More than one candidate had the least entry_weight + cost_to_exit (compared exactly).
  bool tie = false;
  //! What decided: "cost" (one candidate was cheapest), "arcs" (fewest arcs among the cheapest) or
  //! "vertex index" (the lowest index among those); "none" when there was no candidate.
  std::string settled_by = "none";
};

//! The explanation of choosing the candidate that minimises (entry_weight + cost_to_exit, arcs),
//! ties to the first in `candidates` (the lower index): the rule of path_search.hpp.
DecisionExplanation explain_cheapest(std::vector<DecisionCandidate> candidates);

//! A planning policy. One instance serves one thread: it may keep work arrays and caches, but it
//! must not share mutable state with other instances (they run concurrently).
class Planner {
public:
  virtual ~Planner() = default;
  //! Called before each mission; a planner that remembers things between steps resets them here.
  virtual void begin_mission(const MissionStart& start) { (void)start; }
  //! Called once when the mission has ended (not after a failure in the planner itself).
  virtual void end_mission(const MissionOutcome& outcome) { (void)outcome; }
  //! The mission's per-run metrics, called right after end_mission, only for a planner that
  //! declares metrics (PlannerInfo::metrics, planner_metrics.hpp): one value per declared metric,
  //! in declaration order. The values arrive as 0, and the default leaves them so; each must be
  //! finite (a PlannerError otherwise) and a function of the mission, never of timing.
  virtual void report_metrics(std::span<double> values) const { (void)values; }
  //! The next vertex: an out-neighbour of `query.current`, or kNoVertex when the planner sees no
  //! way to an exit (the mission then ends as "stranded"). Anything else is a PlannerError.
  virtual VertexIndex next_vertex(const PlanningQuery& query) = 0;
  //! Why the last next_vertex answered as it did, called right after it with the same query and
  //! only when a trace is being recorded (so it may recompute); nothing when the planner does not say.
  virtual std::optional<DecisionExplanation> explain(const PlanningQuery& query) const {
    (void)query;
    return std::nullopt;
  }
};

//! A planner broke its contract (e.g. returned a vertex that is not a neighbour). The message
//! names the planner; the CLI reports it as one line with exit status 2.
class PlannerError : public UsageError {
public:
  using UsageError::UsageError;
};

} // namespace hazsim
