#include "hazsim/planners/risk_aware_planner.hpp"

#include "hazsim/planners/planner_registry.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hazsim {

const ParameterSet<RiskAwarePlanner::Settings>& RiskAwarePlanner::parameters() {
  static const ParameterSet<Settings> declared =
      ParameterSet<Settings>()
          .number(kEpsilonParameter, &Settings::epsilon)
          .choice("search", &Settings::search, kSearchModeWords,
                  "the lazy incremental search kept across a mission's replans, or a full search per replan (the same "
                  "decisions; for checking)");
  return declared;
}

RiskAwarePlanner::RiskAwarePlanner(const Settings& settings) : epsilon_(settings.epsilon), mode_(settings.search) {
  parameters().require(settings, "risk-aware");
}

RiskAwarePlanner::RiskAwarePlanner() : RiskAwarePlanner(Settings{}) {}

RiskAwarePlanner::RiskAwarePlanner(double epsilon, SearchMode mode) : RiskAwarePlanner(Settings{epsilon, mode}) {}

// Clamped to [epsilon, 1] so that every weight is finite and ≥ 0, as the search requires (a
// survival of 1 + 1e-16 gave -2e-16, and a cycle of such arcs never settled).
double survival_weight(double survival, double epsilon) { return -std::log(std::clamp(survival, epsilon, 1.0)); }

double RiskAwarePlanner::weight(double survival) const { return survival_weight(survival, epsilon_); }

void RiskAwarePlanner::fill_entry_costs(std::span<const double> survival) {
  entry_cost_.resize(survival.size());
  std::transform(survival.begin(), survival.end(), entry_cost_.begin(), [this](double s) { return weight(s); });
}

void RiskAwarePlanner::begin_mission(const MissionStart& start) {
  (void)start;
  searched_ = false;
}

void RiskAwarePlanner::search_fully(const PlanningQuery& query) {
  // Beliefs change only when the team observes something new; until then the last search holds.
  if (!searched_ || query.belief_revision != searched_revision_) {
    fill_entry_costs(query.survival);
    search_.run_vertex_costs(query.graph, entry_cost_, query.exits);
    searched_revision_ = query.belief_revision;
    searched_ = true;
  }
}

bool RiskAwarePlanner::same_map_as_searched(const PlanningQuery& query) const {
  return weighed_map_.matches(query.graph) &&
         std::equal(query.exits.begin(), query.exits.end(), weighed_exits_.begin(), weighed_exits_.end());
}

RiskAwarePlanner::SearchSlot& RiskAwarePlanner::slot_for(const PlanningQuery& query) {
  if (!same_map_as_searched(query)) {
    slots_.clear(); // another map: every slot's search is for the old one
    weighed_map_.remember(query.graph);
    weighed_exits_.assign(query.exits.begin(), query.exits.end());
  }
  for (SearchSlot& slot : slots_) {
    if (slot.tau == query.tau) {
      return slot;
    }
  }
  slots_.emplace_back();
  slots_.back().tau = query.tau;
  return slots_.back();
}

// A slot's first query: every weight, and a search that settles lazily from the exits.
void RiskAwarePlanner::start_slot(SearchSlot& slot, const PlanningQuery& query) {
  slot.weighed_survival.assign(query.survival.begin(), query.survival.end());
  fill_entry_costs(query.survival);
  slot.search.reset(query.graph, entry_cost_, query.exits);
  slot.checkpoint_survival.clear();
  slot.dirty.clear();
}

void RiskAwarePlanner::reweigh(SearchSlot& slot, VertexIndex v, double survival) {
  slot.weighed_survival[v] = survival;
  slot.search.set_entry_cost(v, weight(survival)); // only these logarithms are new
  if (!slot.checkpoint_survival.empty() && !slot.is_dirty[v]) {
    slot.is_dirty[v] = 1;
    slot.dirty.push_back(v);
  }
}

// Makes the weights those of `survival`, taking a logarithm and repairing only where it differs
// from what they were computed from (a caller that does not say what changed).
void RiskAwarePlanner::reweigh_all(SearchSlot& slot, std::span<const double> survival) {
  for (std::size_t v = 0; v < survival.size(); ++v) {
    if (survival[v] != slot.weighed_survival[v]) {
      reweigh(slot, static_cast<VertexIndex>(v), survival[v]);
    }
  }
}

// A mission's start: back to the checkpoint (the search by its undo log, the weighed survivals by
// the dirty list), then the new mission's survivals where they differ from the checkpoint's. When
// both missions began at one ŝ for all, only what either has set is compared; otherwise the
// comparison skips equal 64-byte blocks with memcmp: a start reads the survivals once and touches
// only what differs, instead of comparing every value and copying them all.
void RiskAwarePlanner::roll_back(SearchSlot& slot, const PlanningQuery& query) {
  slot.search.restore();
  for (VertexIndex v : slot.dirty) {
    slot.weighed_survival[v] = slot.checkpoint_survival[v];
    slot.is_dirty[v] = 0;
  }
  slot.dirty.clear();
  const std::span<const double> survival = query.survival;
  if (!std::isnan(query.start_survival) && query.start_survival == slot.checkpoint_start_survival) {
    // Both missions began with ŝ at this value everywhere: they differ at most where either has
    // set ŝ since, so only those vertices are compared (a repeat compares equal the second time).
    const auto compare = [&](VertexIndex v) {
      if (survival[v] != slot.weighed_survival[v]) {
        reweigh(slot, v, survival[v]);
      }
    };
    std::for_each(slot.checkpoint_set.begin(), slot.checkpoint_set.end(), compare);
    std::for_each(query.set_since_start.begin(), query.set_since_start.end(), compare);
    return;
  }
  const std::vector<double>& before = slot.checkpoint_survival;
  constexpr std::size_t kBlock = 8; // doubles per 64 bytes
  for (std::size_t start = 0; start < survival.size(); start += kBlock) {
    const std::size_t end = std::min(survival.size(), start + kBlock);
    if (std::memcmp(&survival[start], &before[start], (end - start) * sizeof(double)) == 0) {
      continue;
    }
    for (std::size_t v = start; v < end; ++v) {
      if (survival[v] != before[v]) {
        reweigh(slot, static_cast<VertexIndex>(v), survival[v]);
      }
    }
  }
}

void RiskAwarePlanner::search_incrementally(const PlanningQuery& query) {
  if (!searched_) {
    // A mission's first query. The labels are the unique fixed point of the weights, so a search
    // rolled back and repaired answers as a fresh one would, whichever missions came before.
    slot_ = &slot_for(query);
    SearchSlot& slot = *slot_;
    if (slot.checkpoint_survival.empty()) {
      start_slot(slot, query); // new, or its first answer never came
    } else {
      roll_back(slot, query);
    }
  } else if (query.all_changed) {
    // A caller that does not say what changed: compare every survival.
    if (query.belief_revision != searched_revision_) {
      reweigh_all(*slot_, query.survival);
    }
  } else {
    for (VertexIndex v : query.changed) {
      reweigh(*slot_, v, query.survival[v]);
    }
  }
  searched_revision_ = query.belief_revision;
  searched_ = true;
}

std::uint64_t RiskAwarePlanner::search_expansions() const {
  std::uint64_t expansions = 0;
  for (const SearchSlot& slot : slots_) {
    expansions += slot.search.expansions();
  }
  return expansions;
}

VertexIndex RiskAwarePlanner::next_vertex(const PlanningQuery& query) {
  around_closures_ = knows_closures(query);
  if (around_closures_) {
    fill_entry_costs(query.survival);
    around_.run(query, entry_cost_);
    return around_.best_successor(query.graph, entry_cost_, query.current);
  }
  if (mode_ == SearchMode::full) {
    search_fully(query);
    return search_.best_successor_vertex_costs(query.graph, entry_cost_, query.current);
  }
  search_incrementally(query);
  const VertexIndex next = slot_->search.best_successor(query.current);
  if (slot_->checkpoint_survival.empty()) {
    // The slot's first answer, with all it settled, is what later missions at this τ start from.
    slot_->search.checkpoint();
    slot_->checkpoint_survival = slot_->weighed_survival;
    slot_->checkpoint_start_survival = query.start_survival;
    slot_->checkpoint_set.assign(query.set_since_start.begin(), query.set_since_start.end());
    slot_->dirty.clear();
    slot_->is_dirty.assign(slot_->weighed_survival.size(), 0);
  }
  return next;
}

std::optional<DecisionExplanation> RiskAwarePlanner::explain(const PlanningQuery& query) const {
  std::vector<DecisionCandidate> candidates;
  for (ArcIndex a : query.graph.out_arcs(query.current)) {
    const VertexIndex w = query.graph.arc(a).target;
    if (around_closures_) {
      const TargetSearch& search = around_.search();
      if (search.cost(w) != kUnreachable && !known_shut(query, a)) {
        candidates.push_back({w, entry_cost_[w], search.cost(w), search.arcs(w) + 1, search.target(w), std::nullopt});
      }
    } else if (mode_ == SearchMode::full) {
      if (search_.cost(w) != kUnreachable) {
        candidates.push_back(
            {w, entry_cost_[w], search_.cost(w), search_.arcs(w) + 1, search_.target(w), std::nullopt});
      }
    } else if (IncrementalTargetSearch& search = slot_->search; search.cost(w) != kUnreachable) {
      candidates.push_back(
          {w, search.entry_cost(w), search.cost(w), search.arcs(w) + 1, search.target(w), std::nullopt});
    }
  }
  return explain_cheapest(std::move(candidates));
}

void register_risk_aware_planner(PlannerRegistry& registry) {
  registry.add("risk-aware",
               "the paper's receding-horizon planner: safest path on weights -log max(s, epsilon), first arc, replan",
               RiskAwarePlanner::parameters().specs(), [](const PlannerParameters& parameters) {
                 return std::make_unique<RiskAwarePlanner>(RiskAwarePlanner::parameters().settings(parameters));
               });
}

} // namespace hazsim
