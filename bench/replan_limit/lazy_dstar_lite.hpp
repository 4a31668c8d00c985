#pragma once
//! \file lazy_dstar_lite.hpp
//! The yardstick of `hazsim bench replan`: a lazy D* Lite written for the benchmark alone, apart
//! from hazsim's own incremental search (map/incremental_target_search.hpp), to measure how close
//! that one is to what the replans need. D* Lite with heuristic 0, searching from every exit over
//! the reversed graph (so D* Lite's moving start needs no key modifier); "lazy": a vertex is settled
//! only when a query needs it. Its layout is the fastest we know for this problem:
//!   - one 40-byte record per vertex (g, rhs, entry cost, heap position), so that settling a vertex
//!     touches one or two cache lines;
//!   - an indexed 4-ary min-heap of the inconsistent vertices (shallower than a binary one);
//!   - checkpoints by an undo log: each record changed since the checkpoint is saved once, so going
//!     back costs what changed, and the heap is put back as it was;
//!   - a mission start compares the new survivals with the checkpoint's in blocks of 64 bytes,
//!     skipping equal blocks with memcmp, and touches only the vertices that differ;
//!   - an answer settles only the current vertex: its best successor is the first out-neighbour
//!     whose offer equals its label (every vertex keyed below it is final once it is settled).
//! Labels are (cost, arcs) pairs compared lexicographically, each offer the same floating-point sum
//! as the full search's, so the answers are TargetSearch's exactly (checked on every call).

#include "hazsim/planners/planner.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim::bench {

class LazyDStarLite {
public:
  //! Starts over on `graph` with these entry costs; nothing is settled yet.
  void reset(const Graph& graph, const std::vector<double>& entry_cost, std::span<const VertexIndex> exits);
  //! Entering w now costs `cost`.
  void set_entry_cost(VertexIndex w, double cost);
  //! The best successor of v: the out-neighbour minimising (entry + cost, arcs + 1), the lowest
  //! index among equals; kNoVertex when no exit can be reached.
  VertexIndex best_successor(VertexIndex v);
  //! Remembers the present state; restore() comes back to it in time proportional to the changes.
  void checkpoint();
  void restore();
  bool has_checkpoint() const { return logging_; }
  double entry_cost(VertexIndex v) const { return records_[v].entry; }

private:
  struct Record {
    double g_cost, rhs_cost, entry;
    std::uint32_t g_arcs, rhs_arcs; // an exit, and only an exit, has rhs (0, 0 arcs)
    std::uint32_t position;         // in the heap, or kOut
  };
  struct Entry { // a queued vertex at its key, so that sifting compares without looking records up
    double cost;
    std::uint32_t arcs;
    VertexIndex vertex;
  };
  struct Undo {
    VertexIndex vertex;
    Record record;
  };
  static constexpr std::uint32_t kOut = 0xffffffffu;

  void touch(VertexIndex v);
  bool lower(double cost_a, std::uint32_t arcs_a, double cost_b, std::uint32_t arcs_b) const {
    return cost_a < cost_b || (cost_a == cost_b && arcs_a < arcs_b);
  }
  static bool heap_less(const Entry& a, const Entry& b) {
    return a.cost < b.cost || (a.cost == b.cost && (a.arcs < b.arcs || (a.arcs == b.arcs && a.vertex < b.vertex)));
  }
  void heap_fix(VertexIndex v);
  void heap_up(std::uint32_t at, Entry entry);
  void heap_down(std::uint32_t at, Entry entry);
  void heap_erase(VertexIndex v);
  void set_rhs(VertexIndex v, double cost, std::uint32_t arcs);
  void recompute_rhs(VertexIndex v);
  void settle(VertexIndex v);

  const Graph* graph_ = nullptr;
  std::vector<Record> records_;
  std::vector<Entry> heap_;
  std::vector<Entry> saved_heap_;
  std::vector<Undo> log_;
  std::vector<std::uint8_t> logged_;
  bool logging_ = false;
};

//! The risk-aware planner's question (safest path on weights −log clamp(ŝ, ε, 1), first arc)
//! answered with LazyDStarLite, one search per τ, each mission rolling back to the checkpoint its
//! τ's first answer left. For replays without closures (the replan benchmark's).
class LimitPlanner final : public Planner {
public:
  explicit LimitPlanner(double epsilon) : epsilon_(epsilon) {}
  void begin_mission(const MissionStart& start) override;
  VertexIndex next_vertex(const PlanningQuery& query) override;

private:
  struct Slot {
    int tau = 0;
    LazyDStarLite search;
    std::vector<double> checkpoint_survival; // what the checkpoint's weights were made from
  };
  double weight(double survival) const;
  Slot& slot_for(const PlanningQuery& query);
  void reweigh_differences(Slot& slot, std::span<const double> survival);
  void reweigh_all(Slot& slot, std::span<const double> survival);

  double epsilon_;
  std::vector<Slot> slots_;
  const Graph* graph_ = nullptr;
  Slot* slot_ = nullptr;
  bool mission_started_ = false;
};

} // namespace hazsim::bench
