#pragma once
//! \file pomcp_tree.hpp
//! The search tree of the pomcp planner (pomcp_planner.hpp): nodes over histories of a simulated
//! walk. A node is the team alive at a vertex after some arcs and what it observed on the way; its
//! actions are the out-arcs it may take, each with its visit count and the sum of the values
//! (probabilities of reaching an exit alive) that simulations through it returned; an action's
//! children are keyed by the observation made on arriving (an opaque byte string, compared
//! exactly). Nodes live in one array and refer to each other by index, so the tree holds no
//! addresses and its iteration order is that of creation: the same simulations build the same tree.

#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hazsim {

class PomcpTree {
public:
  static constexpr std::uint32_t kNoNode = std::numeric_limits<std::uint32_t>::max();

  struct Action {
    VertexIndex target = kNoVertex;
    std::uint32_t visits = 0; //!< simulations through it
    double value_sum = 0;     //!< of their values
    double square_sum = 0;    //!< of their values squared
    //! (observation key, node), in the order the children were made.
    std::vector<std::pair<std::string, std::uint32_t>> children;
    double mean() const { return visits ? value_sum / visits : 0.0; }
    //! The squared standard error of mean(): the sample variance of the values over the visits;
    //! infinite below 2 visits.
    double squared_standard_error() const;
  };
  struct Node {
    VertexIndex vertex = kNoVertex;
    std::uint32_t visits = 0;    //!< simulations through it
    std::vector<Action> actions; //!< in the order of `targets` given to add
  };

  void clear() { nodes_.clear(); }
  std::size_t size() const { return nodes_.size(); }
  bool empty() const { return nodes_.empty(); }
  const Node& node(std::uint32_t index) const { return nodes_[index]; }

  //! A new node at `vertex` whose actions go to `targets`; its index. References into the tree
  //! may not survive it.
  std::uint32_t add(VertexIndex vertex, std::span<const VertexIndex> targets);
  //! The child of action `action` of `node` for observation `key`, or kNoNode.
  std::uint32_t child(std::uint32_t node, std::size_t action, std::string_view key) const;
  void set_child(std::uint32_t node, std::size_t action, std::string key, std::uint32_t child);

  //! UCT (Kocsis & Szepesvári 2006): the first action never tried, else the one maximising
  //! mean + exploration · √(ln N / n), the first of equals. The node must have actions.
  std::size_t select(std::uint32_t node, double exploration) const;
  //! Counts one simulation through action `action` of `node` that returned `value`.
  void update(std::uint32_t node, std::size_t action, double value);

  //! Keeps only the subtree under `keep`, which becomes node 0; every other node is dropped.
  void reroot(std::uint32_t keep);

private:
  std::vector<Node> nodes_;
  std::vector<Node> kept_; // reroot's scratch
};

} // namespace hazsim
