#pragma once
//! \file incremental_target_search.hpp
//! The multi-target search of path_search.hpp made incremental and lazy: Lifelong Planning A*
//! (Koenig, Likhachev, Furcy 2004; D* Lite's core) with heuristic 0, searching from all exits over
//! the reversed graph with vertex entry costs. Each vertex keeps g (its settled label) and rhs (the
//! best label its out-neighbours offer); a vertex whose two differ waits in a priority queue keyed
//! by min(g, rhs). Changing the entry cost of a vertex touches only its in-neighbours' rhs, and a
//! vertex is settled only when its label is asked for, so a replan after 1–3 belief changes
//! re-settles the few vertices whose labels could matter to the current vertex, not the map.
//!
//! Labels are the pairs (cost, arcs) of TargetSearch, compared lexicographically, and each is
//! computed as entry_cost(w) + cost(w) — the same floating-point sum as the full search. The labels
//! are the unique fixed point of label(u) = min over arcs u → w of (entry_cost(w) + cost(w),
//! arcs(w) + 1) (unique because every arc adds one to `arcs`, so a best successor's label is always
//! strictly smaller), and the full search computes that fixed point too: cost(v), arcs(v),
//! best_successor(v) and target(v) equal TargetSearch's exactly, after any sequence of changes.
//!
//! Accessors settle what they need, so they are not const; settling more vertices never changes an
//! answer.

#include "hazsim/map/graph.hpp"
#include "hazsim/map/path_search.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class IncrementalTargetSearch {
public:
  //! Starts over on `graph` (kept by reference until the next reset) with entering w costing
  //! `entry_cost[w]` (≥ 0, copied); nothing is settled yet, so this is O(|V|) and no search.
  void reset(const Graph& graph, std::span<const double> entry_cost, std::span<const VertexIndex> targets);
  //! Entering w now costs `cost` (≥ 0). O(in-degree of w); the search itself waits for a query.
  void set_entry_cost(VertexIndex w, double cost);
  //! The entry cost of w as last set.
  double entry_cost(VertexIndex w) const { return state_[w].entry_cost; }

  //! Settles v: expands queued vertices in label order until v's label is final.
  void settle(VertexIndex v);
  //! Least cost from v to a target (0 at a target; kUnreachable when none can be reached).
  double cost(VertexIndex v) {
    settle(v);
    return state_[v].g_cost;
  }
  //! Arcs on that least-cost path (ties: fewest arcs).
  std::uint32_t arcs(VertexIndex v) {
    settle(v);
    return state_[v].g_arcs;
  }
  //! TargetSearch's best successor: the out-neighbour w minimising (entry_cost(w) + cost(w),
  //! 1 + arcs(w)), ties to the lower index; kNoVertex when no target is reachable.
  VertexIndex best_successor(VertexIndex v);
  //! The target v's best path ends at: v itself at a target, else the target of its best successor.
  VertexIndex target(VertexIndex v);

  //! The graph of the last reset (nullptr before the first).
  const Graph* graph() const { return graph_; }

  //! Makes the present state the one restore() returns to, and starts noting what changes.
  void checkpoint();
  //! Returns to the state of the last checkpoint() exactly — entry costs, labels and queue — in
  //! time proportional to the vertices changed since (each is noted once, with its old values)
  //! and to the queue's length, not to the map. Every mission of a sweep cell starts from the same beliefs, so rolling back
  //! to the state after the cell's first search replaces a repair of the last mission's changes.
  //! Nothing happens before the first checkpoint().
  void restore();

  //! Vertices expanded (taken off the queue) since the last reset: the work done.
  std::uint64_t expansions() const { return expansions_; }

private:
  struct Label {
    double cost;
    std::uint32_t arcs;
  };
  // A queued vertex at its key (cost, arcs), in 16 bytes: the vertex fills the label's padding.
  struct Entry {
    double cost;
    std::uint32_t arcs;
    VertexIndex vertex;
    Label key() const { return Label{cost, arcs}; }
  };

  // Everything the search keeps of a vertex, in one record of 40 bytes: a settle or repair reads
  // all of it for each in-neighbour it looks at, so on a large map one cache miss fetches it
  // (separate arrays per field cost a miss each; measured at 10⁶ vertices, bench replan).
  struct VertexState {
    double entry_cost;
    double g_cost;   // g: the settled label
    double rhs_cost; // rhs: the best label the out-neighbours offer
    std::uint32_t g_arcs;
    std::uint32_t rhs_arcs;
    std::uint32_t slot;     // its position in heap_, kNotQueued when consistent
    std::uint8_t is_target;
    std::uint8_t is_saved;  // noted in saved_ since the checkpoint
    Label g() const { return Label{g_cost, g_arcs}; }
    Label rhs() const { return Label{rhs_cost, rhs_arcs}; }
    void set_g(Label label) {
      g_cost = label.cost;
      g_arcs = label.arcs;
    }
    void set_rhs(Label label) {
      rhs_cost = label.cost;
      rhs_arcs = label.arcs;
    }
  };

  Label key(VertexIndex v) const;
  bool consistent(VertexIndex v) const;
  Label best_offer(VertexIndex u) const;
  void set_rhs(VertexIndex u, Label rhs);
  void requeue(VertexIndex u);
  void place(std::size_t slot, Entry entry);
  void sift_up(std::size_t slot, Entry entry);
  void sift_down(std::size_t slot, Entry entry);
  void remove_slot(std::size_t slot);
  void note(VertexIndex v);
  // The best successor found by settling every out-neighbour (for a target, whose label no
  // neighbour offers).
  VertexIndex best_successor_among_settled(VertexIndex v);

  const Graph* graph_ = nullptr;
  std::vector<VertexState> state_;
  // An indexed binary min-heap on (key, vertex) holding exactly the inconsistent vertices, each
  // once at its current key; state_[v].slot is v's position in it.
  // Removing and re-keying in place keeps the queue as small as the repair, across any number of
  // missions (a lazy-deletion heap kept every stale entry whose key was never reached).
  std::vector<Entry> heap_;
  std::vector<Entry> checkpoint_heap_; // the queue at the checkpoint, which restore() puts back
  // What restore() needs: each vertex changed since the checkpoint, once, with its values then.
  struct Saved {
    VertexIndex vertex;
    double entry_cost;
    Label g;
    Label rhs;
  };
  bool noting_ = false;
  std::vector<Saved> saved_;
  std::uint64_t expansions_ = 0;
};

} // namespace hazsim
