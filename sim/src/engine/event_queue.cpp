#include "hazsim/engine/event_queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace hazsim {

namespace {
// A min-heap on (time, sequence) through std::*_heap, which build max-heaps.
bool later(const Event& a, const Event& b) {
  return a.time != b.time ? a.time > b.time : a.sequence > b.sequence;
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
