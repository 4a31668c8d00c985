#include "hazsim/engine/event_queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace hazsim {

namespace {
// The rank of an event among those due at one instant: the hazard's levels, then closures (a level
// threshold closes at the step that reaches it), then the team's events, so that what the team
// meets at time t is the building of time t, whenever its own events were scheduled.
int instant_rank(EventKind kind) {
  return kind == EventKind::hazard ? 0 : kind == EventKind::closure ? 1 : 2;
}

// A min-heap on (time, instant rank, sequence) through std::*_heap, which build max-heaps.
bool later(const Event& a, const Event& b) {
  if (a.time != b.time) {
    return a.time > b.time;
  }
  const int rank_a = instant_rank(a.kind), rank_b = instant_rank(b.kind);
  if (rank_a != rank_b) {
    return rank_a > rank_b;
  }
  return a.sequence > b.sequence;
}
} // namespace

void EventQueue::clear() {
  heap_.clear();
  sequence_ = 0;
}

void EventQueue::schedule(double time, EventKind kind, VertexIndex vertex, ArcIndex arc) {
  heap_.push_back(Event{time, sequence_++, kind, vertex, arc});
  std::push_heap(heap_.begin(), heap_.end(), later);
}

void EventQueue::schedule_hazard(double time, std::uint32_t group) {
  heap_.push_back(Event{time, sequence_++, EventKind::hazard, kNoVertex, 0, group});
  std::push_heap(heap_.begin(), heap_.end(), later);
}

void EventQueue::schedule_closure(double time, std::uint32_t index) {
  heap_.push_back(Event{time, sequence_++, EventKind::closure, kNoVertex, 0, index});
  std::push_heap(heap_.begin(), heap_.end(), later);
}

Event EventQueue::next() {
  if (heap_.empty()) {
    throw std::logic_error("EventQueue::next on an empty queue");
  }
  std::pop_heap(heap_.begin(), heap_.end(), later);
  const Event event = heap_.back();
  heap_.pop_back();
  return event;
}

} // namespace hazsim
