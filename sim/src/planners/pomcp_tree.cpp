#include "hazsim/planners/pomcp_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hazsim {

std::uint32_t PomcpTree::add(VertexIndex vertex, std::span<const VertexIndex> targets) {
  Node& node = nodes_.emplace_back();
  node.vertex = vertex;
  node.actions.resize(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    node.actions[i].target = targets[i];
  }
  return static_cast<std::uint32_t>(nodes_.size() - 1);
}

std::uint32_t PomcpTree::child(std::uint32_t node, std::size_t action, std::string_view key) const {
  for (const auto& [child_key, child] : nodes_[node].actions[action].children) {
    if (child_key == key) {
      return child;
    }
  }
  return kNoNode;
}

void PomcpTree::set_child(std::uint32_t node, std::size_t action, std::string key, std::uint32_t child) {
  nodes_[node].actions[action].children.emplace_back(std::move(key), child);
}

std::size_t PomcpTree::select(std::uint32_t node, double exploration) const {
  const Node& at = nodes_[node];
  for (std::size_t i = 0; i < at.actions.size(); ++i) {
    if (at.actions[i].visits == 0) {
      return i;
    }
  }
  const double log_visits = std::log(static_cast<double>(at.visits));
  std::size_t best = 0;
  double best_score = -1;
  for (std::size_t i = 0; i < at.actions.size(); ++i) {
    const Action& action = at.actions[i];
    const double score = action.mean() + exploration * std::sqrt(log_visits / action.visits);
    if (score > best_score) {
      best = i;
      best_score = score;
    }
  }
  return best;
}

void PomcpTree::update(std::uint32_t node, std::size_t action, double value) {
  Node& at = nodes_[node];
  ++at.visits;
  ++at.actions[action].visits;
  at.actions[action].value_sum += value;
  at.actions[action].square_sum += value * value;
}

double PomcpTree::Action::squared_standard_error() const {
  if (visits < 2) {
    return std::numeric_limits<double>::infinity();
  }
  const double n = visits;
  const double variance = std::max(0.0, (square_sum - value_sum * value_sum / n) / (n - 1));
  return variance / n;
}

void PomcpTree::reroot(std::uint32_t keep) {
  // Breadth-first from `keep`: each kept node is moved once (a tree: one parent each) and its
  // children are renumbered to their places in the new array.
  kept_.clear();
  kept_.push_back(std::move(nodes_[keep]));
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    for (std::size_t a = 0; a < kept_[i].actions.size(); ++a) {
      for (std::size_t c = 0; c < kept_[i].actions[a].children.size(); ++c) {
        const std::uint32_t old = kept_[i].actions[a].children[c].second;
        kept_[i].actions[a].children[c].second = static_cast<std::uint32_t>(kept_.size());
        kept_.push_back(std::move(nodes_[old])); // may move kept_: index again after it
      }
    }
  }
  std::swap(nodes_, kept_);
  kept_.clear();
}

} // namespace hazsim
