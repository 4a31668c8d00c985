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
  entry_cost_.assign(entry_cost.begin(), entry_cost.end());
  g_.assign(n, Label{kUnreachable, kNoArcs});
  rhs_.assign(n, Label{kUnreachable, kNoArcs});
  is_target_.assign(n, 0);
  heap_.clear();
  slot_.assign(n, kNotQueued);
  noting_ = false;
  saved_.clear();
  checkpoint_heap_.clear();
  is_saved_.assign(n, 0);
  expansions_ = 0;
  for (VertexIndex target : targets) {
    is_target_[target] = 1;
    set_rhs(target, Label{0, 0});
  }
}

IncrementalTargetSearch::Label IncrementalTargetSearch::key(VertexIndex v) const {
  return less(rhs_[v], g_[v]) ? rhs_[v] : g_[v];
}

bool IncrementalTargetSearch::consistent(VertexIndex v) const { return same(g_[v], rhs_[v]); }

// What u's out-neighbours offer it, from their settled labels: the rhs of LPA*.
IncrementalTargetSearch::Label IncrementalTargetSearch::best_offer(VertexIndex u) const {
  if (is_target_[u]) {
    return Label{0, 0};
  }
  Label best{kUnreachable, kNoArcs};
  for (ArcIndex a : graph_->out_arcs(u)) {
    const VertexIndex w = graph_->arc(a).target;
    if (g_[w].cost == kUnreachable) {
      continue;
    }
    const Label offer{entry_cost_[w] + g_[w].cost, g_[w].arcs + 1}; // the full search's sum, in its order
    if (less(offer, best)) {
      best = offer;
    }
  }
  return best;
}

void IncrementalTargetSearch::place(std::size_t slot, Entry entry) {
  heap_[slot] = entry;
  slot_[entry.vertex] = static_cast<std::uint32_t>(slot);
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
  slot_[heap_[slot].vertex] = kNotQueued;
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
  const std::uint32_t slot = slot_[u];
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
  if (noting_ && !is_saved_[v]) {
    is_saved_[v] = 1;
    saved_.push_back(Saved{v, entry_cost_[v], g_[v], rhs_[v]});
  }
}

void IncrementalTargetSearch::checkpoint() {
  for (const Saved& saved : saved_) {
    is_saved_[saved.vertex] = 0;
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
    entry_cost_[saved.vertex] = saved.entry_cost;
    g_[saved.vertex] = saved.g;
    rhs_[saved.vertex] = saved.rhs;
    is_saved_[saved.vertex] = 0;
  }
  saved_.clear();
  // Every label is the checkpoint's again, so the checkpoint's queue is right again, as it was laid
  // out; only the slots of the vertices queued now or then need rewriting.
  for (const Entry& entry : heap_) {
    slot_[entry.vertex] = kNotQueued;
  }
  heap_ = checkpoint_heap_;
  for (std::size_t slot = 0; slot < heap_.size(); ++slot) {
    slot_[heap_[slot].vertex] = static_cast<std::uint32_t>(slot);
  }
}

void IncrementalTargetSearch::set_rhs(VertexIndex u, Label rhs) {
  note(u);
  rhs_[u] = rhs;
  requeue(u);
}

void IncrementalTargetSearch::set_entry_cost(VertexIndex w, double cost) {
  const double old = entry_cost_[w];
  if (old == cost) {
    return;
  }
  note(w);
  entry_cost_[w] = cost;
  const Label settled = g_[w];
  if (settled.cost == kUnreachable) {
    return; // w offers nothing to anyone yet
  }
  const Label old_offer{old + settled.cost, settled.arcs + 1};
  const Label new_offer{cost + settled.cost, settled.arcs + 1};
  for (ArcIndex a : graph_->in_arcs(w)) {
    const VertexIndex p = graph_->arc(a).source;
    if (is_target_[p]) {
      continue;
    }
    if (less(new_offer, rhs_[p])) {
      set_rhs(p, new_offer);
    } else if (same(rhs_[p], old_offer) && less(old_offer, new_offer)) {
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
    if (less(rhs_[u], g_[u])) {
      // Over-consistent: its label is final; tell the vertices with an arc into it.
      g_[u] = rhs_[u];
      const Label offer{entry_cost_[u] + g_[u].cost, g_[u].arcs + 1};
      for (ArcIndex a : graph_->in_arcs(u)) {
        const VertexIndex p = graph_->arc(a).source;
        if (!is_target_[p] && less(offer, rhs_[p])) {
          set_rhs(p, offer);
        }
      }
    } else {
      // Under-consistent (its way out got dearer): unsettle it and whoever took its offer.
      const Label old = g_[u];
      g_[u] = Label{kUnreachable, kNoArcs};
      const Label old_offer{entry_cost_[u] + old.cost, old.arcs + 1};
      for (ArcIndex a : graph_->in_arcs(u)) {
        const VertexIndex p = graph_->arc(a).source;
        if (!is_target_[p] && same(rhs_[p], old_offer)) {
          set_rhs(p, best_offer(p));
        }
      }
      requeue(u);
    }
  }
}

VertexIndex IncrementalTargetSearch::best_successor(VertexIndex v) {
  if (is_target_[v]) {
    return best_successor_among_settled(v); // a target's label (0, 0) is no neighbour's offer
  }
  // Settling v alone is enough: once v is settled, every vertex keyed below v's label is
  // consistent and final, and an out-neighbour offering exactly v's label has a label below it, so
  // it is one of them and shows its final label. The best successor is the first out-neighbour
  // (increasing index, as in the full search) whose offer is v's label; the others need no work.
  settle(v);
  if (g_[v].cost == kUnreachable) {
    return kNoVertex;
  }
  for (ArcIndex a : graph_->out_arcs(v)) {
    const VertexIndex w = graph_->arc(a).target;
    if (g_[w].cost != kUnreachable && same(Label{entry_cost_[w] + g_[w].cost, g_[w].arcs + 1}, g_[v])) {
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
    if (g_[w].cost == kUnreachable) {
      continue;
    }
    const Label candidate{entry_cost_[w] + g_[w].cost, g_[w].arcs + 1};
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
    if (g_[v].cost == kUnreachable) {
      return kNoVertex;
    }
    if (g_[v].arcs == 0) {
      return v;
    }
    v = best_successor(v);
  }
}

} // namespace hazsim
