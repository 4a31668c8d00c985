#include "hazsim/planners/risk_aware_planner.hpp"

#include "hazsim/planners/planner_registry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {

RiskAwarePlanner::RiskAwarePlanner(double epsilon, SearchMode mode) : epsilon_(epsilon), mode_(mode) {
  if (!(epsilon > 0 && epsilon < 1)) {
    throw std::invalid_argument("risk-aware: epsilon must lie in (0, 1)");
  }
}

// Clamped to [epsilon, 1] so that every weight is finite and ≥ 0, as the search requires (a
// survival of 1 + 1e-16 gave -2e-16, and a cycle of such arcs never settled).
double RiskAwarePlanner::weight(double survival) const { return -std::log(std::clamp(survival, epsilon_, 1.0)); }

void RiskAwarePlanner::begin_mission(const MissionStart& start) {
  (void)start;
  searched_ = false;
}

void RiskAwarePlanner::search_fully(const PlanningQuery& query) {
  // Beliefs change only when the team observes something new; until then the last search holds.
  if (!searched_ || query.belief_revision != searched_revision_) {
    entry_cost_.resize(query.survival.size());
    std::transform(query.survival.begin(), query.survival.end(), entry_cost_.begin(),
                   [this](double s) { return weight(s); });
    search_.run_vertex_costs(query.graph, entry_cost_, query.exits);
    searched_revision_ = query.belief_revision;
    searched_ = true;
  }
}

bool RiskAwarePlanner::same_map_as_searched(const PlanningQuery& query) const {
  // The search keeps the graph by address: another object, even with the same content, starts over.
  if (incremental_.graph() != &query.graph || weighed_arcs_.size() != query.graph.arc_count() ||
      !std::equal(query.exits.begin(), query.exits.end(), weighed_exits_.begin(), weighed_exits_.end())) {
    return false;
  }
  for (ArcIndex a = 0; a < query.graph.arc_count(); ++a) {
    if (weighed_arcs_[a].first != query.graph.arc(a).source || weighed_arcs_[a].second != query.graph.arc(a).target) {
      return false;
    }
  }
  return true;
}

void RiskAwarePlanner::search_incrementally(const PlanningQuery& query) {
  // Within a mission the map cannot change; at its first query it is compared with the last one's.
  const bool same_map = (searched_ || same_map_as_searched(query)) && weighed_survival_.size() == query.survival.size();
  if (!same_map) {
    // The first mission on this map: every weight, and a search that settles lazily from the exits.
    weighed_survival_.assign(query.survival.begin(), query.survival.end());
    entry_cost_.resize(query.survival.size());
    std::transform(query.survival.begin(), query.survival.end(), entry_cost_.begin(),
                   [this](double s) { return weight(s); });
    incremental_.reset(query.graph, entry_cost_, query.exits);
    weighed_arcs_.resize(query.graph.arc_count());
    for (ArcIndex a = 0; a < query.graph.arc_count(); ++a) {
      weighed_arcs_[a] = {query.graph.arc(a).source, query.graph.arc(a).target};
    }
    weighed_exits_.assign(query.exits.begin(), query.exits.end());
  } else if (query.all_changed) {
    // A new mission (or a caller that does not say what changed): the labels the last search
    // settled stay valid except where a survival differs — a comparison per vertex, a logarithm
    // and a repair only for those. The labels are the unique fixed point of the weights, so the
    // answers are the same as after a reset, whichever missions this planner ran before.
    if (!searched_ || query.belief_revision != searched_revision_) {
      for (std::size_t v = 0; v < weighed_survival_.size(); ++v) {
        if (query.survival[v] != weighed_survival_[v]) {
          weighed_survival_[v] = query.survival[v];
          incremental_.set_entry_cost(static_cast<VertexIndex>(v), weight(query.survival[v]));
        }
      }
    }
  } else {
    for (VertexIndex v : query.changed) { // only these logarithms are new
      weighed_survival_[v] = query.survival[v];
      incremental_.set_entry_cost(v, weight(query.survival[v]));
    }
  }
  searched_revision_ = query.belief_revision;
  searched_ = true;
}

VertexIndex RiskAwarePlanner::next_vertex(const PlanningQuery& query) {
  if (mode_ == SearchMode::full) {
    search_fully(query);
    return search_.best_successor_vertex_costs(query.graph, entry_cost_, query.current);
  }
  search_incrementally(query);
  return incremental_.best_successor(query.current);
}

std::optional<DecisionExplanation> RiskAwarePlanner::explain(const PlanningQuery& query) const {
  std::vector<DecisionCandidate> candidates;
  for (ArcIndex a : query.graph.out_arcs(query.current)) {
    const VertexIndex w = query.graph.arc(a).target;
    if (mode_ == SearchMode::full) {
      if (search_.cost(w) != kUnreachable) {
        candidates.push_back({w, entry_cost_[w], search_.cost(w), search_.arcs(w) + 1, search_.target(w)});
      }
    } else if (incremental_.cost(w) != kUnreachable) {
      candidates.push_back({w, incremental_.entry_cost(w), incremental_.cost(w), incremental_.arcs(w) + 1,
                            incremental_.target(w)});
    }
  }
  return explain_cheapest(std::move(candidates));
}

void register_risk_aware_planner(PlannerRegistry& registry) {
  registry.add("risk-aware",
               "the paper's receding-horizon planner: safest path on weights -log max(s, epsilon), first arc, replan",
               {ParameterSpec::number("epsilon", RiskAwarePlanner::kDefaultEpsilon,
                                      "estimated survival is clamped below at epsilon before the logarithm")
                    .greater_than(0)
                    .less_than(1),
                ParameterSpec::text("search", "incremental", {"incremental", "full"},
                                    "the lazy incremental search kept across a mission's replans, or a full "
                                    "search per replan (the same decisions; for checking)")},
               [](const PlannerParameters& parameters) {
                 return std::make_unique<RiskAwarePlanner>(parameters.number("epsilon"),
                                                           parameters.text("search") == "full" ? SearchMode::full
                                                                                               : SearchMode::incremental);
               });
}

} // namespace hazsim
