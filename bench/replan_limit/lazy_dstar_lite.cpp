#include "lazy_dstar_lite.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace hazsim::bench {
namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
} // namespace

void LazyDStarLite::reset(const Graph& graph, const std::vector<double>& entry_cost,
                          std::span<const VertexIndex> exits) {
  graph_ = &graph;
  records_.assign(graph.vertex_count(), Record{kInfinity, kInfinity, 0, kNone, kNone, kOut});
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    records_[v].entry = entry_cost[v];
  }
  heap_.clear();
  log_.clear();
  logged_.assign(graph.vertex_count(), 0);
  logging_ = false;
  for (VertexIndex exit : exits) {
    set_rhs(exit, 0, 0);
  }
}

void LazyDStarLite::touch(VertexIndex v) {
  if (logging_ && !logged_[v]) {
    logged_[v] = 1;
    log_.push_back(Undo{v, records_[v]});
  }
}

// ---- the heap: inconsistent vertices by key min(g, rhs), then by index

void LazyDStarLite::heap_up(std::uint32_t at, Entry entry) {
  while (at > 0) {
    const std::uint32_t parent = (at - 1) / 4;
    if (!heap_less(entry, heap_[parent])) break;
    heap_[at] = heap_[parent];
    records_[heap_[at].vertex].position = at;
    at = parent;
  }
  heap_[at] = entry;
  records_[entry.vertex].position = at;
}

void LazyDStarLite::heap_down(std::uint32_t at, Entry entry) {
  const auto size = static_cast<std::uint32_t>(heap_.size());
  while (true) {
    const std::uint32_t first = 4 * at + 1;
    if (first >= size) break;
    std::uint32_t best = first;
    const std::uint32_t end = std::min(first + 4, size);
    for (std::uint32_t c = first + 1; c < end; ++c) {
      if (heap_less(heap_[c], heap_[best])) best = c;
    }
    if (!heap_less(heap_[best], entry)) break;
    heap_[at] = heap_[best];
    records_[heap_[at].vertex].position = at;
    at = best;
  }
  heap_[at] = entry;
  records_[entry.vertex].position = at;
}

void LazyDStarLite::heap_erase(VertexIndex v) {
  const std::uint32_t at = records_[v].position;
  records_[v].position = kOut;
  const Entry last = heap_.back();
  heap_.pop_back();
  if (last.vertex == v) return;
  if (at > 0 && heap_less(last, heap_[(at - 1) / 4])) {
    heap_up(at, last);
  } else {
    heap_down(at, last);
  }
}

// In the heap exactly while inconsistent, at its current key min(g, rhs).
void LazyDStarLite::heap_fix(VertexIndex v) {
  Record& r = records_[v];
  if (r.g_cost == r.rhs_cost && r.g_arcs == r.rhs_arcs) {
    if (r.position != kOut) heap_erase(v);
    return;
  }
  const bool by_rhs = lower(r.rhs_cost, r.rhs_arcs, r.g_cost, r.g_arcs);
  const Entry entry{by_rhs ? r.rhs_cost : r.g_cost, by_rhs ? r.rhs_arcs : r.g_arcs, v};
  if (r.position == kOut) {
    heap_.push_back(entry);
    heap_up(static_cast<std::uint32_t>(heap_.size() - 1), entry);
  } else if (r.position > 0 && heap_less(entry, heap_[(r.position - 1) / 4])) {
    heap_up(r.position, entry);
  } else {
    heap_down(r.position, entry);
  }
}

// ---- labels

void LazyDStarLite::set_rhs(VertexIndex v, double cost, std::uint32_t arcs) {
  touch(v);
  records_[v].rhs_cost = cost;
  records_[v].rhs_arcs = arcs;
  heap_fix(v);
}

void LazyDStarLite::recompute_rhs(VertexIndex v) {
  double cost = kInfinity;
  std::uint32_t arcs = kNone;
  for (ArcIndex a : graph_->out_arcs(v)) {
    const Record& w = records_[graph_->arc(a).target];
    if (w.g_cost == kInfinity) continue;
    const double offer = w.entry + w.g_cost;
    if (lower(offer, w.g_arcs + 1, cost, arcs)) {
      cost = offer;
      arcs = w.g_arcs + 1;
    }
  }
  set_rhs(v, cost, arcs);
}

void LazyDStarLite::set_entry_cost(VertexIndex w, double cost) {
  Record& r = records_[w];
  if (r.entry == cost) return;
  touch(w);
  const double old = r.entry;
  r.entry = cost;
  if (r.g_cost == kInfinity) return;
  const double old_offer = old + r.g_cost, new_offer = cost + r.g_cost;
  const std::uint32_t arcs = r.g_arcs + 1;
  for (ArcIndex a : graph_->in_arcs(w)) {
    const VertexIndex p = graph_->arc(a).source;
    const Record& q = records_[p];
    if (q.rhs_arcs == 0) continue; // an exit
    if (lower(new_offer, arcs, q.rhs_cost, q.rhs_arcs)) {
      set_rhs(p, new_offer, arcs);
    } else if (q.rhs_cost == old_offer && q.rhs_arcs == arcs && new_offer > old_offer) {
      recompute_rhs(p);
    }
  }
}

void LazyDStarLite::settle(VertexIndex v) {
  while (!heap_.empty()) {
    const Record& target = records_[v];
    // v is settled once it is consistent and nothing queued is keyed below its label.
    if (target.g_cost == target.rhs_cost && target.g_arcs == target.rhs_arcs &&
        !lower(heap_[0].cost, heap_[0].arcs, target.g_cost, target.g_arcs)) {
      return;
    }
    const VertexIndex u = heap_[0].vertex;
    touch(u);
    heap_erase(u);
    Record& r = records_[u];
    if (lower(r.rhs_cost, r.rhs_arcs, r.g_cost, r.g_arcs)) {
      r.g_cost = r.rhs_cost;
      r.g_arcs = r.rhs_arcs;
      const double offer = r.entry + r.g_cost;
      const std::uint32_t arcs = r.g_arcs + 1;
      for (ArcIndex a : graph_->in_arcs(u)) {
        const VertexIndex p = graph_->arc(a).source;
        const Record& q = records_[p];
        if (q.rhs_arcs != 0 && lower(offer, arcs, q.rhs_cost, q.rhs_arcs)) set_rhs(p, offer, arcs);
      }
    } else {
      const double old_offer = r.entry + r.g_cost;
      const std::uint32_t old_arcs = r.g_arcs + 1;
      r.g_cost = kInfinity;
      r.g_arcs = kNone;
      for (ArcIndex a : graph_->in_arcs(u)) {
        const VertexIndex p = graph_->arc(a).source;
        const Record& q = records_[p];
        if (q.rhs_arcs != 0 && q.rhs_cost == old_offer && q.rhs_arcs == old_arcs) recompute_rhs(p);
      }
      heap_fix(u);
    }
  }
}

VertexIndex LazyDStarLite::best_successor(VertexIndex v) {
  settle(v);
  const Record& r = records_[v];
  if (r.g_cost == kInfinity) return kNoVertex;
  if (r.rhs_arcs == 0) {
    // An exit's label (0, 0) is no neighbour's offer: settle them all (a mission never asks this).
    VertexIndex best = kNoVertex;
    double cost = kInfinity;
    std::uint32_t arcs = kNone;
    for (ArcIndex a : graph_->out_arcs(v)) {
      const VertexIndex w = graph_->arc(a).target;
      settle(w);
      const Record& x = records_[w];
      if (x.g_cost != kInfinity && lower(x.entry + x.g_cost, x.g_arcs + 1, cost, arcs)) {
        best = w;
        cost = x.entry + x.g_cost;
        arcs = x.g_arcs + 1;
      }
    }
    return best;
  }
  for (ArcIndex a : graph_->out_arcs(v)) {
    const VertexIndex w = graph_->arc(a).target;
    const Record& x = records_[w];
    if (x.g_cost != kInfinity && x.entry + x.g_cost == r.g_cost && x.g_arcs + 1 == r.g_arcs) return w;
  }
  throw std::logic_error("LazyDStarLite: a settled label is no out-neighbour's offer");
}

void LazyDStarLite::checkpoint() {
  for (const Undo& undo : log_) logged_[undo.vertex] = 0;
  log_.clear();
  saved_heap_ = heap_;
  logging_ = true;
}

void LazyDStarLite::restore() {
  if (!logging_) return;
  // Positions move without a record being logged (a sift moves its neighbours), so they are
  // rewritten from the heaps, not taken from the log: out for every vertex queued now, then the
  // checkpoint's layout for the vertices queued then.
  for (const Entry& entry : heap_) records_[entry.vertex].position = kOut;
  for (const Undo& undo : log_) {
    records_[undo.vertex] = undo.record;
    records_[undo.vertex].position = kOut;
    logged_[undo.vertex] = 0;
  }
  log_.clear();
  heap_ = saved_heap_;
  for (std::uint32_t at = 0; at < heap_.size(); ++at) records_[heap_[at].vertex].position = at;
}

// ---- the planner

double LimitPlanner::weight(double survival) const { return -std::log(std::clamp(survival, epsilon_, 1.0)); }

LimitPlanner::Slot& LimitPlanner::slot_for(const PlanningQuery& query) {
  if (graph_ != &query.graph) {
    slots_.clear();
    graph_ = &query.graph;
  }
  for (Slot& slot : slots_) {
    if (slot.tau == query.tau) return slot;
  }
  slots_.emplace_back(); // may move the others: slot_ is set from the returned reference

  slots_.back().tau = query.tau;
  return slots_.back();
}

// After restore(): the weights are the checkpoint's; make them those of `survival`, visiting only
// the 64-byte blocks of survivals that differ from the checkpoint's.
void LimitPlanner::reweigh_differences(Slot& slot, std::span<const double> survival) {
  const std::vector<double>& before = slot.checkpoint_survival;
  constexpr std::size_t kBlock = 8; // doubles per 64 bytes
  const std::size_t n = survival.size();
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t end = std::min(n, start + kBlock);
    if (std::memcmp(&survival[start], &before[start], (end - start) * sizeof(double)) == 0) continue;
    for (std::size_t v = start; v < end; ++v) {
      if (survival[v] != before[v]) slot.search.set_entry_cost(static_cast<VertexIndex>(v), weight(survival[v]));
    }
  }
}

void LimitPlanner::reweigh_all(Slot& slot, std::span<const double> survival) {
  for (std::size_t v = 0; v < survival.size(); ++v) {
    slot.search.set_entry_cost(static_cast<VertexIndex>(v), weight(survival[v]));
  }
}

void LimitPlanner::begin_mission(const MissionStart&) { mission_started_ = true; }

VertexIndex LimitPlanner::next_vertex(const PlanningQuery& query) {
  if (!query.closed.empty() || !query.closed_arcs.empty()) {
    throw std::logic_error("LimitPlanner: closures are not part of the replan benchmark");
  }
  if (mission_started_ || slot_ == nullptr) {
    slot_ = &slot_for(query);
    if (!slot_->search.has_checkpoint()) {
      std::vector<double> entry(query.survival.size());
      for (std::size_t v = 0; v < entry.size(); ++v) entry[v] = weight(query.survival[v]);
      slot_->search.reset(query.graph, entry, query.exits);
      slot_->checkpoint_survival.assign(query.survival.begin(), query.survival.end());
    } else {
      slot_->search.restore();
      reweigh_differences(*slot_, query.survival);
    }
  } else if (query.all_changed) {
    reweigh_all(*slot_, query.survival);
  } else {
    for (VertexIndex v : query.changed) slot_->search.set_entry_cost(v, weight(query.survival[v]));
  }
  mission_started_ = false;
  const VertexIndex next = slot_->search.best_successor(query.current);
  if (!slot_->search.has_checkpoint()) slot_->search.checkpoint(); // the first answer's state
  return next;
}

} // namespace hazsim::bench
