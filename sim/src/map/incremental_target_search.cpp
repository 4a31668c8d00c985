#include "hazsim/map/incremental_target_search.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace hazsim {
namespace {
constexpr std::uint32_t kNoArcs = std::numeric_limits<std::uint32_t>::max();

template <class Label> bool less(const Label& a, const Label& b) {
  return a.cost < b.cost || (a.cost == b.cost && a.arcs < b.arcs);
}
template <class Label> bool same(const Label& a, const Label& b) { return a.cost == b.cost && a.arcs == b.arcs; }

constexpr std::uint32_t kNotQueued = std::numeric_limits<std::uint32_t>::max();

// The queue's order: by key, then by vertex (which only orders equal keys).
template <class Entry> bool before(const Entry& a, const Entry& b) {
  return a.cost < b.cost || (a.cost == b.cost && (a.arcs < b.arcs || (a.arcs == b.arcs && a.vertex < b.vertex)));
}
} // namespace

void IncrementalTargetSearch::reset(const Graph& graph, std::span<const double> entry_cost,
                                    std::span<const VertexIndex> targets) {
  const std::size_t n = graph.vertex_count();
  graph_ = &graph;
  state_.resize(n);
  for (VertexIndex v = 0; v < n; ++v) {
    state_[v] = VertexState{entry_cost[v], kUnreachable, kUnreachable, kNoArcs, kNoArcs, kNotQueued, 0, 0};
  }
  heap_.clear();
  noting_ = false;
  saved_.clear();
  checkpoint_heap_.clear();
  expansions_ = 0;
  for (VertexIndex target : targets) {
    state_[target].is_target = 1;
    set_rhs(target, Label{0, 0});
  }
}

IncrementalTargetSearch::Label IncrementalTargetSearch::key(VertexIndex v) const {
  const VertexState& s = state_[v];
  return less(s.rhs(), s.g()) ? s.rhs() : s.g();
}

bool IncrementalTargetSearch::consistent(VertexIndex v) const { return same(state_[v].g(), state_[v].rhs()); }

// What u's out-neighbours offer it, from their settled labels: the rhs of LPA*.
IncrementalTargetSearch::Label IncrementalTargetSearch::best_offer(VertexIndex u) const {
  if (state_[u].is_target) {
    return Label{0, 0};
  }
  Label best{kUnreachable, kNoArcs};
  for (ArcIndex a : graph_->out_arcs(u)) {
    const VertexState& w = state_[graph_->arc(a).target];
    if (w.g_cost == kUnreachable) {
      continue;
    }
    const Label offer{w.entry_cost + w.g_cost, w.g_arcs + 1}; // the full search's sum, in its order
    if (less(offer, best)) {
      best = offer;
    }
  }
  return best;
}

void IncrementalTargetSearch::place(std::size_t slot, Entry entry) {
  heap_[slot] = entry;
  state_[entry.vertex].slot = static_cast<std::uint32_t>(slot);
}

void IncrementalTargetSearch::sift_up(std::size_t slot, Entry entry) {
  while (slot > 0) {
    const std::size_t parent = (slot - 1) / 2;
    if (!before(entry, heap_[parent])) {
      break;
    }
    place(slot, heap_[parent]);
    slot = parent;
  }
  place(slot, entry);
}

void IncrementalTargetSearch::sift_down(std::size_t slot, Entry entry) {
  const std::size_t size = heap_.size();
  while (true) {
    std::size_t child = 2 * slot + 1;
    if (child >= size) {
      break;
    }
    if (child + 1 < size && before(heap_[child + 1], heap_[child])) {
      ++child;
    }
    if (!before(heap_[child], entry)) {
      break;
    }
    place(slot, heap_[child]);
    slot = child;
  }
  place(slot, entry);
}

void IncrementalTargetSearch::remove_slot(std::size_t slot) {
  state_[heap_[slot].vertex].slot = kNotQueued;
  const Entry last = heap_.back();
  heap_.pop_back();
  if (slot < heap_.size()) {
    // The last entry fills the hole and moves whichever way its key says.
    if (slot > 0 && before(last, heap_[(slot - 1) / 2])) {
      sift_up(slot, last);
    } else {
      sift_down(slot, last);
    }
  }
}

// After u's g or rhs changed: queued at its new key while inconsistent, out of the queue otherwise.
void IncrementalTargetSearch::requeue(VertexIndex u) {
  const std::uint32_t slot = state_[u].slot;
  if (consistent(u)) {
    if (slot != kNotQueued) {
      remove_slot(slot);
    }
    return;
  }
  const Label label = key(u);
  const Entry entry{label.cost, label.arcs, u};
  if (slot == kNotQueued) {
    heap_.push_back(entry);
    sift_up(heap_.size() - 1, entry);
  } else if (slot > 0 && before(entry, heap_[(slot - 1) / 2])) {
    sift_up(slot, entry);
  } else {
    sift_down(slot, entry);
  }
}

void IncrementalTargetSearch::note(VertexIndex v) {
  VertexState& s = state_[v];
  if (noting_ && !s.is_saved) {
    s.is_saved = 1;
    saved_.push_back(Saved{v, s.entry_cost, s.g(), s.rhs()});
  }
}

void IncrementalTargetSearch::checkpoint() {
  for (const Saved& saved : saved_) {
    state_[saved.vertex].is_saved = 0;
  }
  saved_.clear();
  checkpoint_heap_ = heap_;
  noting_ = true;
}

void IncrementalTargetSearch::restore() {
  if (!noting_) {
    return;
  }
  for (const Saved& saved : saved_) {
    VertexState& s = state_[saved.vertex];
    s.entry_cost = saved.entry_cost;
    s.set_g(saved.g);
    s.set_rhs(saved.rhs);
    s.is_saved = 0;
  }
  saved_.clear();
  // Every label is the checkpoint's again, so the checkpoint's queue is right again, as it was laid
  // out; only the slots of the vertices queued now or then need rewriting.
  for (const Entry& entry : heap_) {
    state_[entry.vertex].slot = kNotQueued;
  }
  heap_ = checkpoint_heap_;
  for (std::size_t slot = 0; slot < heap_.size(); ++slot) {
    state_[heap_[slot].vertex].slot = static_cast<std::uint32_t>(slot);
  }
}

void IncrementalTargetSearch::set_rhs(VertexIndex u, Label rhs) {
  note(u);
  state_[u].set_rhs(rhs);
  requeue(u);
}

void IncrementalTargetSearch::set_entry_cost(VertexIndex w, double cost) {
  const double old = state_[w].entry_cost;
  if (old == cost) {
    return;
  }
  note(w);
  state_[w].entry_cost = cost;
  const Label settled = state_[w].g();
  if (settled.cost == kUnreachable) {
    return; // w offers nothing to anyone yet
  }
  const Label old_offer{old + settled.cost, settled.arcs + 1};
  const Label new_offer{cost + settled.cost, settled.arcs + 1};
  for (ArcIndex a : graph_->in_arcs(w)) {
    const VertexIndex p = graph_->arc(a).source;
    const VertexState& s = state_[p];
    if (s.is_target) {
      continue;
    }
    if (less(new_offer, s.rhs())) {
      set_rhs(p, new_offer);
    } else if (same(s.rhs(), old_offer) && less(old_offer, new_offer)) {
      set_rhs(p, best_offer(p)); // its best offer got dearer: look at all of them again
    }
  }
}

void IncrementalTargetSearch::settle(VertexIndex v) {
  while (!heap_.empty()) {
    if (consistent(v) && !less(heap_.front().key(), key(v))) {
      return;
    }
    const VertexIndex u = heap_.front().vertex;
    remove_slot(0);
    ++expansions_;
    note(u);
    VertexState& s = state_[u];
    if (less(s.rhs(), s.g())) {
      // Over-consistent: its label is final; tell the vertices with an arc into it.
      s.set_g(s.rhs());
      const Label offer{s.entry_cost + s.g_cost, s.g_arcs + 1};
      for (ArcIndex a : graph_->in_arcs(u)) {
        const VertexIndex p = graph_->arc(a).source;
        const VertexState& ps = state_[p];
        if (!ps.is_target && less(offer, ps.rhs())) {
          set_rhs(p, offer);
        }
      }
    } else {
      // Under-consistent (its way out got dearer): unsettle it and whoever took its offer.
      const Label old = s.g();
      s.set_g(Label{kUnreachable, kNoArcs});
      const Label old_offer{s.entry_cost + old.cost, old.arcs + 1};
      for (ArcIndex a : graph_->in_arcs(u)) {
        const VertexIndex p = graph_->arc(a).source;
        const VertexState& ps = state_[p];
        if (!ps.is_target && same(ps.rhs(), old_offer)) {
          set_rhs(p, best_offer(p));
        }
      }
      requeue(u);
    }
  }
}

VertexIndex IncrementalTargetSearch::best_successor(VertexIndex v) {
  if (state_[v].is_target) {
    return best_successor_among_settled(v); // a target's label (0, 0) is no neighbour's offer
  }
  // Settling v alone is enough: once v is settled, every vertex keyed below v's label is
  // consistent and final, and an out-neighbour offering exactly v's label has a label below it, so
  // it is one of them and shows its final label. The best successor is the first out-neighbour
  // (increasing index, as in the full search) whose offer is v's label; the others need no work.
  settle(v);
  const Label label = state_[v].g();
  if (label.cost == kUnreachable) {
    return kNoVertex;
  }
  for (ArcIndex a : graph_->out_arcs(v)) {
    const VertexIndex w = graph_->arc(a).target;
    const VertexState& s = state_[w];
    if (s.g_cost != kUnreachable && same(Label{s.entry_cost + s.g_cost, s.g_arcs + 1}, label)) {
      return w;
    }
  }
  throw std::logic_error("IncrementalTargetSearch: a settled label is no out-neighbour's offer");
}

VertexIndex IncrementalTargetSearch::best_successor_among_settled(VertexIndex v) {
  VertexIndex best = kNoVertex;
  Label best_label{kUnreachable, kNoArcs};
  for (ArcIndex a : graph_->out_arcs(v)) { // increasing target index: the first of equals wins
    const VertexIndex w = graph_->arc(a).target;
    settle(w);
    const VertexState& s = state_[w];
    if (s.g_cost == kUnreachable) {
      continue;
    }
    const Label candidate{s.entry_cost + s.g_cost, s.g_arcs + 1};
    if (less(candidate, best_label)) {
      best = w;
      best_label = candidate;
    }
  }
  return best;
}

VertexIndex IncrementalTargetSearch::target(VertexIndex v) {
  // Labels fall strictly along best successors, so this ends at a target (arcs 0).
  while (true) {
    settle(v);
    if (state_[v].g_cost == kUnreachable) {
      return kNoVertex;
    }
    if (state_[v].g_arcs == 0) {
      return v;
    }
    v = best_successor(v);
  }
}

} // namespace hazsim
