#include "hazsim/planners/hindsight_planner.hpp"

#include "hazsim/core/danger_draw.hpp"
#include "hazsim/fusion/fusion.hpp"

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/planners/spatial_planner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hazsim {

HindsightPlanner::HindsightPlanner(std::int64_t samples, UnknownImages unknown, double epsilon,
                                   std::optional<SpatialBeliefSettings> spread)
    : samples_(samples), unknown_(unknown), epsilon_(epsilon) {
  Settings declared;
  declared.samples = samples;
  declared.epsilon = epsilon;
  parameters().require(declared, "hindsight");
  if (spread) {
    if (unknown != UnknownImages::prior) {
      throw std::invalid_argument("hindsight: spatial beliefs replace the prior, so unknown must be \"prior\"");
    }
    spatial_.emplace(*spread);
  }
}

double HindsightPlanner::weight(double survival) const { return survival_weight(survival, epsilon_); }

void HindsightPlanner::sample_world(const PlanningQuery& query, std::span<const DangerPmf> marginals) {
  const ObservationSimulator& simulator = *query.observations;
  for (VertexIndex v = 0; v < weights_.size(); ++v) {
    if (query.observed[v]) {
      continue; // weights_ holds the team's estimate
    }
    const std::uint32_t image =
        marginals.empty() ? sample_unknown_image(simulator, unknown_, v, query.random)
                          : simulator.sample_image_of_level(level_at(marginals[v], query.random.uniform()), query.random);
    weights_[v] = weight(survival_probability(simulator.truth(image), query.tau));
  }
}

VertexIndex HindsightPlanner::next_vertex(const PlanningQuery& query) {
  const Graph& graph = query.graph;
  const auto neighbours = graph.out_arcs(query.current);
  mean_survival_.assign(neighbours.size(), 0.0);
  mean_arcs_.assign(neighbours.size(), 0.0);
  world_survival_.assign(neighbours.size() * static_cast<std::size_t>(samples_), -1.0);
  const bool sampling = query.observations != nullptr && query.observed.size() == query.survival.size();
  const std::int64_t worlds = sampling ? samples_ : 1;
  weights_.resize(query.survival.size());
  const std::span<const DangerPmf> marginals =
      sampling && spatial_ ? spatial_->spread(graph, query.beliefs, query.observed, query.prior)
                           : std::span<const DangerPmf>();
  for (std::int64_t world = 0; world < worlds; ++world) {
    std::transform(query.survival.begin(), query.survival.end(), weights_.begin(),
                   [this](double s) { return weight(s); });
    if (sampling) {
      sample_world(query, marginals);
    }
    search_.run(query, weights_);
    for (std::size_t i = 0; i < neighbours.size(); ++i) {
      const VertexIndex w = graph.arc(neighbours[i]).target;
      if (search_.search().cost(w) != kUnreachable && !known_shut(query, neighbours[i])) {
        const double survival = std::exp(-(weights_[w] + search_.search().cost(w)));
        mean_survival_[i] += survival;
        mean_arcs_[i] += 1.0 + search_.search().arcs(w);
        world_survival_[static_cast<std::size_t>(world) * neighbours.size() + i] = survival;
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
  count_decision(chosen, static_cast<std::size_t>(worlds));
  return best;
}

// For the metrics: was this a choice, and did the sampled worlds disagree about it? A world
// disagrees when some other neighbour's way out survives strictly better in it than the chosen one's.
void HindsightPlanner::count_decision(std::size_t chosen, std::size_t worlds) {
  const std::size_t n = mean_arcs_.size();
  if (std::count_if(mean_arcs_.begin(), mean_arcs_.end(), [](double arcs) { return arcs != 0; }) < 2) {
    return;
  }
  ++decisions_;
  std::size_t disagreeing = 0;
  for (std::size_t world = 0; world < worlds; ++world) {
    const double* survival = world_survival_.data() + world * n;
    disagreeing += std::any_of(survival, survival + n, [&](double s) { return s > survival[chosen]; }) ? 1 : 0;
  }
  contested_ += disagreeing > 0 ? 1 : 0;
}

void HindsightPlanner::begin_mission(const MissionStart& start) {
  (void)start;
  decisions_ = 0;
  contested_ = 0;
}

void HindsightPlanner::report_metrics(std::span<double> values) const {
  values[0] = static_cast<double>(decisions_);
  values[1] = static_cast<double>(contested_);
}

const ParameterSet<HindsightPlanner::Settings>& HindsightPlanner::parameters() {
  static const ParameterSet<Settings> declared =
      ParameterSet<Settings>()
          .integer("samples", &Settings::samples, ParameterRange::closed(1, 100000), "worlds sampled per replan")
          .choice("unknown", &Settings::unknown, kUnknownImagesWords, kUnknownImagesDoc)
          .choice("beliefs", &Settings::beliefs, kHindsightBeliefsWords,
                  "an unobserved vertex's level: from the prior, or from its marginal under the spreading field of "
                  "the spatial planner (needs unknown = \"prior\")")
          .number(kCouplingParameter, &Settings::coupling)
          .number(kEpsilonParameter, &Settings::epsilon);
  return declared;
}

void register_hindsight_planner(PlannerRegistry& registry) {
  registry.add("hindsight",
               "hindsight optimisation: the first arc with the best mean survival over sampled worlds",
               HindsightPlanner::parameters().specs(),
               [](const PlannerParameters& parameters) {
                 const HindsightPlanner::Settings settings = HindsightPlanner::parameters().settings(parameters);
                 const bool spatial = settings.beliefs == HindsightBeliefs::spatial;
                 if (spatial && settings.unknown != UnknownImages::prior) {
                   throw PlannerParameterError("beliefs",
                                               "beliefs = \"spatial\" draws unobserved levels instead of the prior, "
                                               "so it needs unknown = \"prior\"");
                 }
                 std::optional<SpatialBeliefSettings> spread;
                 if (spatial) {
                   spread = SpatialBeliefSettings{};
                   spread->coupling = settings.coupling;
                 }
                 return std::make_unique<HindsightPlanner>(settings.samples, settings.unknown, settings.epsilon, spread);
               },
               {},
               {{"decisions", "replans at which two or more neighbours reach an exit: the choices made"},
                {"contested", "decisions the sampled worlds did not agree on: in one or more, another neighbour's way out "
                              "survives better"}});
}

} // namespace hazsim
