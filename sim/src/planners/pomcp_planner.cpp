#include "hazsim/planners/pomcp_planner.hpp"

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/map/hop_distances.hpp"

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hazsim {

namespace {

constexpr VertexIndex kUnset = std::numeric_limits<VertexIndex>::max() - 1; // not kNoVertex

// An observation's bit: would the team believe the vertex more likely deadly than not?
bool looks_deadly(double survival) { return survival < 0.5; }

void append_bit(std::string& key, std::size_t& bits, bool bit) {
  if (bits % 8 == 0) {
    key.push_back('\0');
  }
  if (bit) {
    key.back() = static_cast<char>(key.back() | (1 << (bits % 8)));
  }
  ++bits;
}

} // namespace

PomcpPlanner::PomcpPlanner(const Settings& settings) : settings_(settings) { parameters().require(settings, "pomcp"); }

void PomcpPlanner::begin_mission(const MissionStart& start) {
  (void)start;
  forget();
  predicted_.reset();
  range_known_.clear(); // another mission may be on another map
}

void PomcpPlanner::forget() {
  tree_.clear();
  have_tree_ = false;
  kept_nodes_ = 0;
}

void PomcpPlanner::search_root_policy(const PlanningQuery& query) {
  weights_.resize(query.survival.size());
  std::transform(query.survival.begin(), query.survival.end(), weights_.begin(),
                 [this](double s) { return survival_weight(s, settings_.epsilon); });
  search_.run(query, weights_);
  successor_.assign(query.survival.size(), kUnset);

}

VertexIndex PomcpPlanner::successor(const Graph& graph, VertexIndex v) {
  if (successor_[v] == kUnset) {
    successor_[v] = search_.best_successor(graph, weights_, v);
  }
  return successor_[v];
}

// A node's actions: the out-arcs whose targets reach an exit, and that the team does not know are
// shut (without known closures every weight is finite, so this is a property of the map alone), in
// increasing target order.
std::uint32_t PomcpPlanner::add_node(const Graph& graph, VertexIndex v) {
  targets_.clear();
  for (ArcIndex a : graph.out_arcs(v)) {
    if (const VertexIndex w = graph.arc(a).target;
        search_.search().cost(w) != kUnreachable && search_.arc_cost(graph, weights_, a) != kUnreachable) {
      targets_.push_back(w);
    }
  }
  return tree_.add(v, targets_);
}

// The vertices within `range` arcs of v along arcs, v excluded, nearest first, then by index.
const std::vector<VertexIndex>& PomcpPlanner::in_range(const Graph& graph, VertexIndex v, std::uint32_t range) {
  if (range_known_.size() != graph.vertex_count() || range_of_ != range) {
    range_known_.assign(graph.vertex_count(), 0);
    range_.resize(graph.vertex_count());
    range_of_ = range;
  }
  if (!range_known_[v]) {
    const std::vector<std::uint32_t> hops = hop_distances(graph, v, range, false);
    std::vector<VertexIndex>& near = range_[v];
    near.clear();
    for (VertexIndex u = 0; u < hops.size(); ++u) {
      if (u != v && hops[u] != kFarAway) {
        near.push_back(u);
      }
    }
    std::stable_sort(near.begin(), near.end(), [&](VertexIndex a, VertexIndex b) { return hops[a] < hops[b]; });
    range_known_[v] = 1;
  }
  return range_[v];
}

std::uint32_t PomcpPlanner::image(const PlanningQuery& query, VertexIndex v) {
  if (image_stamp_[v] != stamp_) {
    image_[v] = sample_unknown_image(*query.observations, settings_.unknown, v, query.random);
    image_stamp_[v] = stamp_;
  }
  return image_[v];
}

double PomcpPlanner::entry_survival(const PlanningQuery& query, VertexIndex v) {
  if (query.observed[v]) {
    return query.survival[v];
  }
  return survival_probability(query.observations->truth(image(query, v)), query.tau);
}

// What the team would learn on arriving at v in this simulation, as the tree's key.
void PomcpPlanner::observe_around(const PlanningQuery& query, VertexIndex v, std::string& key) {
  key.clear();
  std::size_t bits = 0;
  for (VertexIndex u : in_range(query.graph, v, query.sensing_range)) {
    if (query.observed[u] || seen_stamp_[u] == stamp_) {
      continue;
    }
    seen_stamp_[u] = stamp_;
    const DangerPmf belief = query.observations->observe(image(query, u), query.random);
    append_bit(key, bits, looks_deadly(survival_probability(belief, query.tau)));
  }
}

// The team alive at `node`'s vertex with `arcs` arcs left: one UCT descent, its value backed up.
double PomcpPlanner::simulate(const PlanningQuery& query, std::uint32_t node, std::uint64_t arcs) {
  if (arcs == 0 || tree_.node(node).actions.empty()) {
    return 0;
  }
  const std::size_t action = tree_.select(node, exploration_);
  const VertexIndex w = tree_.node(node).actions[action].target;
  double value = entry_survival(query, w);
  if (!query.graph.is_exit(w)) {
    std::string key;
    observe_around(query, w, key);
    std::uint32_t child = tree_.child(node, action, key);
    if (child != PomcpTree::kNoNode) {
      value *= simulate(query, child, arcs - 1);
    } else {
      if (tree_.size() < static_cast<std::size_t>(settings_.max_nodes)) { // at the cap: a rollout, no node
        child = add_node(query.graph, w);
        tree_.set_child(node, action, std::move(key), child);
      }
      value *= rollout(query, w, arcs - 1);
    }
  }
  tree_.update(node, action, value);
  return value;
}

// The root beliefs' safest way out of v, scored with the particle's survival.
double PomcpPlanner::rollout(const PlanningQuery& query, VertexIndex v, std::uint64_t arcs) {
  if (search_.search().cost(v) == kUnreachable || search_.search().arcs(v) > arcs) {
    return 0;
  }
  double value = 1;
  for (std::uint32_t walked = search_.search().arcs(v); walked > 0; --walked) { // following successors ends at an exit
    v = successor(query.graph, v);
    value *= entry_survival(query, v);
  }
  return value;
}

// The root action of highest mean (ties: more visits, then the lower index), unless the risk-aware
// choice `safest` is within `confidence` standard errors of it: then `safest`.
VertexIndex PomcpPlanner::choose(VertexIndex safest) const {
  const PomcpTree::Node& root = tree_.node(0);
  const PomcpTree::Action* best = nullptr;
  const PomcpTree::Action* fallback = nullptr;
  for (const PomcpTree::Action& action : root.actions) { // increasing target: the first of equals wins
    fallback = action.target == safest ? &action : fallback;
    if (action.visits == 0) {
      continue;
    }
    if (best == nullptr || action.mean() > best->mean() ||
        (action.mean() == best->mean() && action.visits > best->visits)) {
      best = &action;
    }
  }
  if (best == nullptr || fallback == nullptr || best == fallback) {
    return best ? best->target : safest;
  }
  const double gain = best->mean() - fallback->mean();
  const double noise = std::sqrt(best->squared_standard_error() + fallback->squared_standard_error());
  // (Confidence 0 is the plain highest mean, even where the noise is unknown: 0 · ∞ is no bound.)
  return settings_.confidence == 0 || gain > settings_.confidence * noise ? best->target : safest;
}

// Whether `query` is the step after the last decision, taken as it answered and with the beliefs
// it planned on unchanged where the team had looked; `action` is then the root action taken.
bool PomcpPlanner::continues_last_decision(const PlanningQuery& query, std::size_t& action) {
  if (!have_tree_ || last_graph_ != &query.graph || query.step != last_step_ + 1 || query.tau != last_tau_ ||
      query.current != last_choice_ || last_observed_.size() != query.observed.size()) {
    return false;
  }
  const auto& actions = tree_.node(0).actions;
  const auto taken = std::find_if(actions.begin(), actions.end(),
                                  [&](const PomcpTree::Action& a) { return a.target == query.current; });
  if (taken == actions.end()) {
    return false;
  }
  action = static_cast<std::size_t>(taken - actions.begin());
  for (VertexIndex v = 0; v < last_observed_.size(); ++v) {
    if (last_observed_[v] && (!query.observed[v] || query.survival[v] != last_survival_[v])) {
      return false;
    }
  }
  return true;
}

// Descends to the child of the action taken and the real observation and keeps its subtree.
bool PomcpPlanner::reuse_tree(const PlanningQuery& query) {
  std::size_t action = 0;
  if (!continues_last_decision(query, action)) {
    return false;
  }
  real_key_.clear();
  std::size_t bits = 0;
  std::size_t newly_observed = 0;
  for (VertexIndex u : in_range(query.graph, query.current, query.sensing_range)) {
    if (!last_observed_[u]) {
      if (!query.observed[u]) {
        return false; // the team did not look where the tree assumed it would
      }
      append_bit(real_key_, bits, looks_deadly(query.survival[u]));
      ++newly_observed;
    }
  }
  std::size_t observed_before = 0;
  std::size_t observed_now = 0;
  for (VertexIndex v = 0; v < last_observed_.size(); ++v) {
    observed_before += last_observed_[v];
    observed_now += query.observed[v] ? 1 : 0;
  }
  if (observed_now != observed_before + newly_observed) {
    return false; // something was observed out of range
  }
  const std::uint32_t child = tree_.child(0, action, real_key_);
  if (child == PomcpTree::kNoNode) {
    return false;
  }
  tree_.reroot(child);
  return true;
}

void PomcpPlanner::remember(const PlanningQuery& query, VertexIndex chosen) {
  have_tree_ = chosen != kNoVertex;
  last_graph_ = &query.graph;
  last_step_ = query.step;
  last_tau_ = query.tau;
  last_choice_ = chosen;
  last_observed_.assign(query.observed.begin(), query.observed.end());
  last_survival_.assign(query.survival.begin(), query.survival.end());
}

VertexIndex PomcpPlanner::next_vertex(const PlanningQuery& query) {
  const Graph& graph = query.graph;
  search_root_policy(query);
  const bool sampling = query.observations != nullptr && query.observed.size() == query.survival.size() &&
                        std::find(query.observed.begin(), query.observed.end(), 0) != query.observed.end();
  if (!sampling) {
    forget(); // nothing to learn or nothing to sample it with: the risk-aware choice
    if (!predicted_) {
      predicted_ = std::exp(-search_.search().cost(query.current));
    }
    return search_.best_successor(graph, weights_, query.current);
  }
  const bool reused = reuse_tree(query);
  kept_nodes_ = reused ? tree_.size() : 0;
  if (!reused) {
    tree_.clear();
    add_node(graph, query.current);
  }
  if (tree_.node(0).actions.empty()) {
    forget();
    return kNoVertex;
  }
  const std::size_t n = graph.vertex_count();
  if (image_.size() != n) {
    image_.assign(n, 0);
    image_stamp_.assign(n, 0);
    seen_stamp_.assign(n, 0);
    stamp_ = 0;
  }
  // UCT's constant is the range of the values compared (Silver & Veness): survival probabilities
  // on the scale of the root's own, which the risk-aware estimate V̂ gives.
  exploration_ = settings_.exploration * std::exp(-search_.search().cost(query.current));
  const std::uint64_t told = settings_.depth > 0 ? static_cast<std::uint64_t>(settings_.depth) : 4 * n;
  const std::uint64_t arcs = query.arcs_left > 0 ? std::min<std::uint64_t>(told, query.arcs_left) : told;
  for (std::int64_t s = 0; s < settings_.simulations; ++s) {
    if (++stamp_ == 0) { // wrapped: no stale stamp may match
      std::fill(image_stamp_.begin(), image_stamp_.end(), 0);
      std::fill(seen_stamp_.begin(), seen_stamp_.end(), 0);
      stamp_ = 1;
    }
    (void)simulate(query, 0, arcs);
  }
  const VertexIndex chosen = choose(successor(graph, query.current));
  if (!predicted_) {
    double best = 0;
    for (const auto& action : tree_.node(0).actions) {
      best = std::max(best, action.mean());
    }
    predicted_ = best;
  }
  remember(query, chosen);
  return chosen;
}

void PomcpPlanner::report_metrics(std::span<double> values) const { values[0] = predicted_.value_or(0.0); }

const ParameterSet<PomcpPlanner::Settings>& PomcpPlanner::parameters() {
  static const ParameterSet<Settings> declared =
      ParameterSet<Settings>()
          .integer("simulations", &Settings::simulations, ParameterRange::closed(1, 10000000),
                   "simulations (tree descents) per decision")
          .number("exploration", &Settings::exploration, ParameterRange::closed(0, 100),
                  "UCT's exploration constant, times the risk-aware estimate of the root's survival (the scale of the "
                  "values compared)")
          .number("confidence", &Settings::confidence, ParameterRange::closed(0, 100),
                  "standard errors by which a root action's mean must beat the risk-aware choice's to be taken "
                  "instead (0: the highest mean)")
          .choice("unknown", &Settings::unknown, kUnknownImagesWords, kUnknownImagesDoc)
          .integer("depth", &Settings::depth, ParameterRange::closed(0, 1000000),
                   "arcs a simulation may walk before it counts as lost (0: the arcs left, or 4·|V|)")
          .integer("max_nodes", &Settings::max_nodes, ParameterRange::closed(1, 100000000),
                   "nodes the tree may hold; at the cap new histories are rolled out without a node")
          .number(kEpsilonParameter, &Settings::epsilon);
  return declared;
}

void register_pomcp_planner(PlannerRegistry& registry) {
  registry.add("pomcp", "Monte Carlo tree search over beliefs (POMCP): UCT on simulated worlds and observations",
               PomcpPlanner::parameters().specs(),
               [](const PlannerParameters& parameters) {
                 return std::make_unique<PomcpPlanner>(PomcpPlanner::parameters().settings(parameters));
               },
               {},
               {{"predicted_success", "the success its first decision expected in its own model: the root's best "
                                      "mean value over its simulations (the risk-aware estimate where it did not "
                                      "search; 0 when the start had no way out)"}});
}

} // namespace hazsim
