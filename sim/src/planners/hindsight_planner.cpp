#include "hazsim/planners/hindsight_planner.hpp"

#include "hazsim/fusion/fusion.hpp"

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {

HindsightPlanner::HindsightPlanner(std::int64_t samples, UnknownImages unknown, double epsilon)
    : samples_(samples), unknown_(unknown), epsilon_(epsilon) {
  if (samples < 1 || !(epsilon > 0 && epsilon < 1)) {
    throw std::invalid_argument("hindsight: samples must be ≥ 1 and epsilon in (0, 1)");
  }
}

double HindsightPlanner::weight(double survival) const { return survival_weight(survival, epsilon_); }

void HindsightPlanner::sample_world(const PlanningQuery& query) {
  const ObservationSimulator& simulator = *query.observations;
  for (VertexIndex v = 0; v < weights_.size(); ++v) {
    if (query.observed[v]) {
      continue; // weights_ holds the team's estimate
    }
    const std::uint32_t image = sample_unknown_image(simulator, unknown_, v, query.random);
    weights_[v] = weight(survival_probability(simulator.truth(image), query.tau));
  }
}

VertexIndex HindsightPlanner::next_vertex(const PlanningQuery& query) {
  const Graph& graph = query.graph;
  const auto neighbours = graph.out_arcs(query.current);
  mean_survival_.assign(neighbours.size(), 0.0);
  mean_arcs_.assign(neighbours.size(), 0.0);
  const bool sampling = query.observations != nullptr && query.observed.size() == query.survival.size();
  const std::int64_t worlds = sampling ? samples_ : 1;
  weights_.resize(query.survival.size());
  for (std::int64_t world = 0; world < worlds; ++world) {
    std::transform(query.survival.begin(), query.survival.end(), weights_.begin(),
                   [this](double s) { return weight(s); });
    if (sampling) {
      sample_world(query);
    }
    search_.run_vertex_costs(graph, weights_, query.exits);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const VertexIndex w = graph.arc(neighbours[i]).target;
      if (search_.cost(w) != kUnreachable) {
        mean_survival_[i] += std::exp(-(weights_[w] + search_.cost(w)));
        mean_arcs_[i] += 1.0 + search_.arcs(w);
      }
    }
  }
  // The sums compare as the means do: every neighbour was scored in the same worlds.
  VertexIndex best = kNoVertex;
  std::size_t chosen = 0;
  for (std::size_t i = 0; i < neighbours.size(); ++i) { // increasing target index: the first of equals wins
    if (mean_arcs_[i] == 0) {
      continue; // reaches no exit (in one world, so in all: only weights differ between them)
    }
    if (best == kNoVertex || mean_survival_[i] > mean_survival_[chosen] ||
        (mean_survival_[i] == mean_survival_[chosen] && mean_arcs_[i] < mean_arcs_[chosen])) {
      best = graph.arc(neighbours[i]).target;
      chosen = i;
    }
  }
  return best;
}

void register_hindsight_planner(PlannerRegistry& registry) {
  registry.add("hindsight",
               "hindsight optimisation: the first arc with the best mean survival over sampled worlds",
               {ParameterSpec::integer("samples", HindsightPlanner::kDefaultSamples,
                                       "worlds sampled per replan")
                    .at_least(1)
                    .at_most(100000),
                unknown_images_parameter(),
                epsilon_parameter()},
               [](const PlannerParameters& parameters) {
                 return std::make_unique<HindsightPlanner>(
                     parameters.integer("samples"),
                     unknown_images(parameters),
                     parameters.number("epsilon"));
               });
}

} // namespace hazsim
