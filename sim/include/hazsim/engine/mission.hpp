#pragma once
//! \file mission.hpp
//! One mission: a team led by a planner from the run's start towards an exit, as a sequence of
//! discrete events (event_queue.hpp). At the start and on every arrival the team observes the
//! out-neighbours it has not observed yet (or, under an evolving hazard, that changed since it
//! observed them), as its modality allows; the planner picks the next
//! vertex; walking an arc takes length / speed; entering vertex j the team survives iff the danger
//! drawn for that entry is ≤ τ. The mission ends at an exit (success), on a deadly draw, at the
//! step cap, when the planner sees no way out, or trapped when every way out has closed.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/engine/event_queue.hpp"
#include "hazsim/engine/mission_trace.hpp"
#include "hazsim/core/danger.hpp"
#include "hazsim/planners/planner.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

class Experiment;
class PlannerRegistry;
struct PlannerSpec;
struct World;

// MissionEnd, how a mission ended, is in planners/planner.hpp (planners are told it).

//! The record of a run a cell did not simulate: a precision sweep's cell that had already met its
//! target (docs/semantics.md §6.4). Not a way a mission ends — no planner is ever told it — so it
//! is not a MissionEnd enumerator; results store it as end code 255.
inline constexpr MissionEnd kRunSkipped = static_cast<MissionEnd>(255);

inline const EnumText<MissionEnd> kMissionEndWords{{MissionEnd::exit, "exit"},
                                                   {MissionEnd::hazard, "hazard"},
                                                   {MissionEnd::step_cap, "step-cap"},
                                                   {MissionEnd::stranded, "stranded"},
                                                   {MissionEnd::trapped, "trapped"},
                                                   {kRunSkipped, "skipped"}};
inline std::string_view mission_end_name(MissionEnd end) { return kMissionEndWords.name(end); }
//! Whether a stored end code is one: a MissionEnd, or kRunSkipped.
inline bool is_end_code(std::uint8_t code) {
  return code <= static_cast<std::uint8_t>(MissionEnd::trapped) || code == static_cast<std::uint8_t>(kRunSkipped);
}

//! What a sweep records of every mission.
struct MissionRecord {
  MissionEnd end = MissionEnd::exit;
  std::uint32_t steps = 0;        //!< arcs walked
  std::uint32_t replans = 0;      //!< planner calls
  double time = 0;                //!< seconds, at the end
  double path_length = 0;         //!< metres walked
  VertexIndex final_vertex = 0;   //!< the exit, the deadly vertex, or where it stopped
  bool success() const { return end == MissionEnd::exit; }
  bool skipped() const { return end == kRunSkipped; }
  bool operator==(const MissionRecord&) const = default;
};

//! Per-thread work arrays for missions, sized O(|V|) and reused from mission to mission.
struct MissionWorkspace {
  std::vector<DangerPmf> belief;
  std::vector<double> survival;
  std::vector<std::uint8_t> observed;
  std::vector<std::uint32_t> visits;
  std::vector<std::uint32_t> word_scratch;
  std::vector<std::uint32_t> hops;        //!< breadth-first distances of a sensing range > 1
  std::vector<VertexIndex> in_range;      //!< the vertices it reaches
  std::vector<VertexIndex> changed;       //!< ŝ changed since the last planner query
  std::vector<VertexIndex> queried_changed; //!< what the current query reports as changed
  // Under an evolving hazard only:
  std::vector<std::uint32_t> image;        //!< the pool image each vertex shows now
  std::vector<std::uint32_t> version;      //!< how many times each vertex has changed so far
  std::vector<std::uint32_t> seen_version; //!< the version of each vertex when the team last observed it
  std::vector<std::uint8_t> listed;        //!< 1 for the vertices in `changed` (a vertex may change twice)
  std::vector<double> observed_at;         //!< when the team last observed each vertex
  // With closures only (mission_closures.hpp):
  std::vector<std::uint8_t> closed, closed_arcs;           //!< what has closed so far, per vertex and arc
  std::vector<std::uint8_t> known_closed, known_closed_arcs; //!< what of it the team knows
  EventQueue events;
  // So that a mission starts in time proportional to what the last one changed, not to the map:
  // the vertices whose belief, ŝ, observed flag, observation time or visits a mission wrote, and
  // what every other vertex holds since the arrays were last filled. Between missions the
  // workspace belongs to the stepper: whoever else writes those arrays must set `untouched.valid`
  // to false.
  struct Untouched {
    bool valid = false;
    std::size_t vertices = 0;
    DangerPmf belief{};
    double survival = 0;
  } untouched;
  std::vector<VertexIndex> touched;
};

//! Simulates `cell` of the experiment in `world` with `planner` (an instance made for that
//! cell's planner spec). With `trace`, every event is appended with a readable detail and its
//! structured data (mission_trace.hpp), and every planner call with a copy of the beliefs, the
//! estimates ŝ and the observed flags it saw (O(|V|) per call, paid only when tracing: the sweep
//! passes no trace). `metrics`, when not empty, receives the
//! planner's per-run metrics (Planner::report_metrics): one value per metric of the cell's
//! PlannerSpec, which must be its size; a non-finite value is a PlannerError naming the metric.
MissionRecord simulate_mission(const Experiment& experiment, std::size_t cell, const World& world, Planner& planner,
                               MissionWorkspace& workspace, std::vector<TraceEntry>* trace = nullptr,
                               std::span<double> metrics = {});

//! A planner of `spec` from the registry; a failure of its factory is a PlannerError naming it.
std::unique_ptr<Planner> make_planner(const PlannerRegistry& registry, const PlannerSpec& spec);

//! Replays run `run` of `cell` from scratch — the same computation the sweep makes. With
//! `metrics`, it is set to the planner's per-run metrics (empty when its planner declares none).
MissionRecord replay_mission(const Experiment& experiment, const PlannerRegistry& registry, std::size_t cell,
                             std::uint64_t run, std::vector<TraceEntry>* trace = nullptr,
                             std::vector<double>* metrics = nullptr);

//! "t=12.300 arrive 16 …" lines for a trace, naming vertices by their ids.
std::string format_trace(const Experiment& experiment, const std::vector<TraceEntry>& trace);

} // namespace hazsim
