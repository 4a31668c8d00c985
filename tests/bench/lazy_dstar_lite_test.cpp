// The replan benchmark's yardstick (bench/replan_limit/lazy_dstar_lite.hpp) against the full
// search: long replays of random weight changes on random graphs, grids and a path, with
// checkpoints and roll-backs, comparing the best successor after every change. The benchmark
// checks it again on every recorded replan; this checks it on questions no mission asks.

#include "lazy_dstar_lite.hpp"

#include "hazsim/core/rng.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/path_search.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace hazsim {
namespace {

// Risk-aware-like weights; half from a few shared values, so that ties between paths are common.
double random_weight(RandomStream& random) {
  static const double kShared[] = {0.0, -std::log(0.2), -std::log(0.6), -std::log(1e-6)};
  return random.below(2) == 0 ? kShared[random.below(4)] : -std::log(std::max(random.uniform(), 1e-6));
}

Graph random_graph(std::uint64_t seed, std::uint32_t n, std::uint32_t links) {
  RandomStream random(seed, RandomPurpose::test, 1);
  GraphBuilder builder("random", /*directed=*/random.below(2) == 0);
  for (std::uint32_t v = 0; v < n; ++v) {
    Vertex vertex;
    vertex.id = std::to_string(v);
    vertex.exit = v % 7 == 3;
    builder.add_vertex(vertex, "");
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> seen;
  for (std::uint32_t l = 0; l < links; ++l) {
    const auto a = static_cast<std::uint32_t>(random.below(n));
    const auto b = static_cast<std::uint32_t>(random.below(n));
    if (a == b || std::find(seen.begin(), seen.end(), std::make_pair(std::min(a, b), std::max(a, b))) != seen.end()) {
      continue;
    }
    seen.emplace_back(std::min(a, b), std::max(a, b));
    builder.add_link(std::to_string(a), std::to_string(b), std::nullopt, "");
  }
  return std::move(builder).build();
}

// `steps` rounds of 1–3 weight changes (sometimes a tenth of the map); after each, the best
// successor of a walking vertex, and sometimes of every vertex, against the full search. Missions
// end at exits and dead ends; a new one rolls back to the checkpoint (with the checkpoint's
// weights), starts over, or goes on.
std::uint64_t replay(const Graph& graph, std::uint64_t seed, std::uint64_t steps) {
  const std::size_t n = graph.vertex_count();
  RandomStream random(seed, RandomPurpose::test, 2);
  std::vector<double> weight(n), checkpoint_weight;
  for (double& w : weight) w = random_weight(random);
  bench::LazyDStarLite search;
  search.reset(graph, weight, graph.exits());
  TargetSearch full;
  auto current = static_cast<VertexIndex>(random.below(n));
  std::uint64_t compared = 0;
  for (std::uint64_t step = 0; step < steps; ++step) {
    const std::uint64_t count = random.below(30) == 0 ? std::max<std::uint64_t>(1, n / 10) : 1 + random.below(3);
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto v = static_cast<VertexIndex>(random.below(n));
      weight[v] = random_weight(random);
      search.set_entry_cost(v, weight[v]);
    }
    full.run_vertex_costs(graph, weight, graph.exits());
    const bool everyone = random.below(10) == 0;
    for (VertexIndex v = everyone ? 0 : current; v < (everyone ? n : current + 1); ++v) {
      const VertexIndex expected = full.best_successor_vertex_costs(graph, weight, v);
      const VertexIndex got = search.best_successor(v);
      EXPECT_EQ(got, expected) << "step " << step << " at vertex " << v;
      if (got != expected) return compared;
      ++compared;
    }
    const VertexIndex next = full.best_successor_vertex_costs(graph, weight, current);
    if (next == kNoVertex || graph.is_exit(next) || random.below(40) == 0) {
      const std::uint64_t choice = random.below(3);
      if (choice == 0 && search.has_checkpoint()) {
        search.restore();
        weight = checkpoint_weight;
      } else if (choice == 1) {
        search.reset(graph, weight, graph.exits());
      }
      if (!search.has_checkpoint() || random.below(5) == 0) {
        search.checkpoint();
        checkpoint_weight = weight;
      }
      current = static_cast<VertexIndex>(random.below(n));
    } else {
      current = next;
    }
  }
  return compared;
}

TEST(LazyDStarLite, AgreesWithTheFullSearchOnRandomGraphs) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const Graph graph = random_graph(seed, 40 + 5 * static_cast<std::uint32_t>(seed), 120);
    EXPECT_GT(replay(graph, seed, 400), 400u) << "seed " << seed;
  }
}

TEST(LazyDStarLite, AgreesWithTheFullSearchOnGridsAndAPath) {
  EXPECT_GT(replay(grid_map(GridSpec{12, 17, 1.0}), 5, 600), 600u);
  EXPECT_GT(replay(grid_map(GridSpec{1, 30, 1.0}), 6, 300), 300u);
}

} // namespace
} // namespace hazsim
