#include "hazsim/map/incremental_target_search.hpp"

#include <algorithm>
#include <limits>

namespace hazsim {
namespace {
constexpr std::uint32_t kNoArcs = std::numeric_limits<std::uint32_t>::max();

template <class Label> bool less(const Label& a, const Label& b) {
  return a.cost < b.cost || (a.cost == b.cost && a.arcs < b.arcs);
}
template <class Label> bool same(const Label& a, const Label& b) { return a.cost == b.cost && a.arcs == b.arcs; }

// A min-heap on (key, vertex); the vertex only orders equal keys.
struct Later {
  template <class Entry> bool operator()(const Entry& a, const Entry& b) const {
    if (!same(a.key, b.key)) {
      return less(b.key, a.key);
    }
    return a.vertex > b.vertex;
  }
};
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
  expansions_ = 0;
  for (VertexIndex target : targets) {
    is_target_[target] = 1;
    rhs_[target] = Label{0, 0};
    push(target);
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

void IncrementalTargetSearch::push(VertexIndex u) {
  heap_.push_back(Entry{key(u), u});
  std::push_heap(heap_.begin(), heap_.end(), Later{});
}

// Every inconsistent vertex keeps a live entry at its current key, so a new one is needed only
// when it turns inconsistent or its key moves.
void IncrementalTargetSearch::set_rhs(VertexIndex u, Label rhs) {
  const bool was_consistent = consistent(u);
  const Label before = key(u);
  rhs_[u] = rhs;
  if (!consistent(u) && (was_consistent || !same(key(u), before))) {
    push(u);
  }
}

bool IncrementalTargetSearch::drop_stale_top() {
  while (!heap_.empty()) {
    const Entry& top = heap_.front();
    if (!consistent(top.vertex) && same(top.key, key(top.vertex))) {
      return true;
    }
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    heap_.pop_back();
  }
  return false;
}

void IncrementalTargetSearch::set_entry_cost(VertexIndex w, double cost) {
  const double old = entry_cost_[w];
  if (old == cost) {
    return;
  }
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
  while (drop_stale_top()) {
    if (consistent(v) && !less(heap_.front().key, key(v))) {
      return;
    }
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    const VertexIndex u = heap_.back().vertex;
    heap_.pop_back();
    ++expansions_;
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
      if (!consistent(u)) {
        push(u);
      }
    }
  }
}

VertexIndex IncrementalTargetSearch::best_successor(VertexIndex v) {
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
