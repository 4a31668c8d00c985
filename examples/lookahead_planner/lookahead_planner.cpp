// A one-step lookahead planner plugged into hazsim from outside its source tree, the second
// example of docs/writing-a-planner.md: it plans on what the team would see one arc ahead.
//
// For each neighbour w of the current vertex it simulates, `samples` times, arriving at w: every
// not-yet-observed out-neighbour of w shows an image drawn from its segment's pool and is observed
// with the cell's modality (the query's ObservationSimulator, which knows the pools but not the
// images a run drew). With those simulated beliefs it finds the safest path from w to an exit,
// as the risk-aware planner does (weights −log max(ŝ, ε)), and scores w by the mean of
// ŝ_w · Π ŝ along that path. It enters the best-scoring w; among equal scores the one whose ways
// out have fewer arcs on average (without it, a team that believes every vertex safe, all scores
// 1, would walk back and forth until the step cap), then the lower index. A rule of the
// "plan on sampled observations" kind; hazsim's issue on planners beyond the paper names the
// stronger ones (hindsight optimisation, POMCP).

#include <hazsim/map/path_search.hpp>
#include <hazsim/planners/planner_registry.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace {

constexpr double kEpsilon = 1e-6; // as the risk-aware planner's default

double survival(const hazsim::DangerPmf& belief, int tau) {
  double sum = 0;
  for (int d = 1; d <= tau; ++d) sum += belief[static_cast<std::size_t>(d - 1)];
  return sum;
}

double weight(double survival) { return -std::log(std::clamp(survival, kEpsilon, 1.0)); }

class LookaheadPlanner final : public hazsim::Planner {
public:
  explicit LookaheadPlanner(std::int64_t samples) : samples_(samples) {}

  hazsim::VertexIndex next_vertex(const hazsim::PlanningQuery& query) override {
    const hazsim::Graph& graph = query.graph;
    cost_.resize(query.survival.size());
    std::transform(query.survival.begin(), query.survival.end(), cost_.begin(), weight);
    hazsim::VertexIndex best = hazsim::kNoVertex;
    Score best_score{0, 0};
    for (hazsim::ArcIndex a : graph.out_arcs(query.current)) { // increasing target index
      const hazsim::VertexIndex w = graph.arc(a).target;
      const Score score = lookahead_score(query, w);
      if (score.survival > best_score.survival ||
          (score.survival == best_score.survival && score.survival > 0 && score.arcs < best_score.arcs)) {
        best = w;
        best_score = score;
      }
    }
    return best; // kNoVertex when no neighbour reaches an exit
  }

private:
  struct Score {
    double survival; // mean estimated survival of entering w and leaving by the safest way
    double arcs;     // mean arcs of that way
  };

  // Means over simulated arrivals at w.
  Score lookahead_score(const hazsim::PlanningQuery& query, hazsim::VertexIndex w) {
    const hazsim::Graph& graph = query.graph;
    revealed_.clear();
    if (query.observations != nullptr && !query.observed.empty()) {
      for (hazsim::ArcIndex a : graph.out_arcs(w)) {
        const hazsim::VertexIndex u = graph.arc(a).target;
        if (!query.observed[u] && u != query.current) revealed_.push_back(u);
      }
    }
    const std::int64_t rounds = revealed_.empty() ? 1 : samples_;
    double total = 0, arcs = 0;
    for (std::int64_t round = 0; round < rounds; ++round) {
      simulated_ = cost_;
      for (hazsim::VertexIndex u : revealed_) {
        const std::uint32_t image = query.observations->sample_image(u, query.random);
        simulated_[u] = weight(survival(query.observations->observe(image, query.random), query.tau));
      }
      search_.run_vertex_costs(graph, simulated_, query.exits);
      if (search_.cost(w) != hazsim::kUnreachable) {
        total += std::exp(-(simulated_[w] + search_.cost(w)));
        arcs += search_.arcs(w);
      }
    }
    return {total / static_cast<double>(rounds), arcs / static_cast<double>(rounds)};
  }

  std::int64_t samples_;
  std::vector<double> cost_, simulated_;
  std::vector<hazsim::VertexIndex> revealed_;
  hazsim::TargetSearch search_;
};

} // namespace

extern "C" void hazsim_register_planners(hazsim::PlannerRegistry& registry) {
  registry.add("lookahead", "one arc ahead on simulated observations: the neighbour with the best mean way out",
               {hazsim::ParameterSpec::integer("samples", 8, "simulated arrivals per neighbour").at_least(1).at_most(10000)},
               [](const hazsim::PlannerParameters& parameters) -> std::unique_ptr<hazsim::Planner> {
                 return std::make_unique<LookaheadPlanner>(parameters.integer("samples"));
               });
}
