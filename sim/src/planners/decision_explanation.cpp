#include "hazsim/planners/planner.hpp"

namespace hazsim {

DecisionExplanation explain_cheapest(std::vector<DecisionCandidate> candidates) {
  DecisionExplanation explanation;
  explanation.candidates = std::move(candidates);
  const std::vector<DecisionCandidate>& all = explanation.candidates;
  if (all.empty()) {
    return explanation;
  }
  // The same comparison as TargetSearch::best_successor: total cost, then arcs, first of equals.
  std::size_t best = 0;
  for (std::size_t k = 1; k < all.size(); ++k) {
    const double total = all[k].entry_weight + all[k].cost_to_exit;
    const double best_total = all[best].entry_weight + all[best].cost_to_exit;
    if (total < best_total || (total == best_total && all[k].arcs < all[best].arcs)) {
      best = k;
    }
  }
  explanation.chosen = all[best].vertex;
  const double least = all[best].entry_weight + all[best].cost_to_exit;
  std::size_t cheapest = 0, fewest_arcs = 0;
  for (const DecisionCandidate& candidate : all) {
    if (candidate.entry_weight + candidate.cost_to_exit == least) {
      ++cheapest;
      fewest_arcs += candidate.arcs == all[best].arcs ? 1 : 0;
    }
  }
  explanation.tie = cheapest > 1;
  explanation.settled_by = cheapest == 1 ? "cost" : fewest_arcs == 1 ? "arcs" : "vertex index";
  return explanation;
}

} // namespace hazsim
