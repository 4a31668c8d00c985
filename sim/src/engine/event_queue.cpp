#include "hazsim/engine/event_queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace hazsim {

namespace {
// A min-heap on (time, not a hazard event, sequence) through std::*_heap, which build max-heaps. The
// hazard goes first at one instant so that what the team meets at time t is the hazard of time t,
// whenever its own events were scheduled.
bool later(const Event& a, const Event& b) {
  if (a.time != b.time) {
    return a.time > b.time;
  }
  const bool a_hazard = a.kind == EventKind::hazard;
  if (a_hazard != (b.kind == EventKind::hazard)) {
    return !a_hazard;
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
