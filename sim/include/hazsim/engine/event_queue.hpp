#pragma once
//! \file event_queue.hpp
//! The discrete-event queue of a mission. Events are ordered by time; at one instant a change of the
//! hazard comes first, then a closure, then the team's events, and otherwise events happen in the order they were
//! scheduled (sequence number), so a mission is a deterministic sequence whatever the number of
//! events due at one instant (and several teams could share one queue).

#include "hazsim/core/enum_text.hpp"
#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <string_view>
#include <vector>

namespace hazsim {

enum class EventKind : std::uint8_t {
  observe,        //!< the team observes the not-yet-observed out-neighbours of `vertex`
  replan,         //!< the planner chooses the next vertex
  depart,         //!< the team leaves `vertex` along `arc`
  arrive,         //!< the team reaches `vertex`
  survival_check, //!< the danger of `vertex` is drawn: survive iff D ≤ τ
  exit,           //!< the team is out, alive (mission success)
  death,          //!< the danger exceeded τ
  step_cap,       //!< the mission walked the step cap without getting out
  stranded,       //!< the planner sees no way to an exit
  hazard,         //!< the hazard changes: group `group` of the run's HazardTimeline (no `vertex`)
  closure,        //!< closure `group` of the run's HazardTimeline takes effect (no `vertex`)
  trapped,        //!< no exit can be reached any more: every way out has closed
};

inline const EnumText<EventKind> kEventWords{
    {EventKind::observe, "observe"}, {EventKind::replan, "replan"},     {EventKind::depart, "depart"},
    {EventKind::arrive, "arrive"},   {EventKind::survival_check, "survival"}, {EventKind::exit, "exit"},
    {EventKind::death, "death"},     {EventKind::step_cap, "step-cap"}, {EventKind::stranded, "stranded"},
    {EventKind::hazard, "hazard"},   {EventKind::closure, "closure"},   {EventKind::trapped, "trapped"}};
inline std::string_view event_name(EventKind kind) { return kEventWords.name(kind); }

struct Event {
  double time = 0;
  std::uint64_t sequence = 0;
  EventKind kind = EventKind::observe;
  VertexIndex vertex = kNoVertex;
  ArcIndex arc = 0; //!< for depart and arrive
  std::uint32_t group = 0; //!< for hazard and closure
};

class EventQueue {
public:
  //! Empties the queue and restarts the sequence numbers.
  void clear();
  void schedule(double time, EventKind kind, VertexIndex vertex, ArcIndex arc = 0);
  //! A hazard event: the changes of `group` happen at `time`.
  void schedule_hazard(double time, std::uint32_t group);
  //! A closure event: closure `index` of the run's timeline takes effect at `time`.
  void schedule_closure(double time, std::uint32_t index);
  bool empty() const { return heap_.empty(); }
  //! Removes and returns the earliest event (ties: the first scheduled).
  Event next();

private:
  std::vector<Event> heap_;
  std::uint64_t sequence_ = 0;
};

} // namespace hazsim
