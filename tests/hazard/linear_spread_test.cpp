// The linear-spread hazard: the authors' recursion recomputed by hand, their rounding, the draws'
// keys and distributions, and when a trajectory has settled.
#include "hazsim/hazard/linear_spread.hpp"

#include "hazsim/map/graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace hazsim {
namespace {

Graph graph_of(std::size_t vertices, const std::vector<std::pair<int, int>>& links) {
  GraphBuilder builder("test", false);
  for (std::size_t v = 0; v < vertices; ++v) {
    Vertex vertex;
    vertex.id = std::to_string(v);
    builder.add_vertex(vertex, "test");
  }
  for (const auto& [a, b] : links) {
    builder.add_link(std::to_string(a), std::to_string(b), std::nullopt, "test");
  }
  builder.set_exit("0", true, "test");
  return std::move(builder).build();
}

// λ of the link a–b in both of its slots.
void set_spread(const UndirectedAdjacency& adjacency, LinearSpreadDraws& draws, VertexIndex a, VertexIndex b,
                double lambda) {
  for (std::uint32_t slot = adjacency.first(a); slot < adjacency.first(a + 1); ++slot) {
    if (adjacency.neighbour(slot) == b) {
      draws.spread[slot] = lambda;
      draws.spread[adjacency.reverse(slot)] = lambda;
    }
  }
}

TEST(HazardLevel, RoundsHalfToEvenAsPythonDoesAndSaturatesToOneThroughFive) {
  EXPECT_EQ(hazard_level(1.5), 2);
  EXPECT_EQ(hazard_level(2.5), 2); // Python: round(2.5) == 2
  EXPECT_EQ(hazard_level(3.5), 4);
  EXPECT_EQ(hazard_level(4.5), 4);
  EXPECT_EQ(hazard_level(2.4999999), 2);
  EXPECT_EQ(hazard_level(2.5000001), 3);
  EXPECT_EQ(hazard_level(0.5), 1);  // round gives 0, the floor 1
  EXPECT_EQ(hazard_level(-3.0), 1);
  EXPECT_EQ(hazard_level(5.5), 5);  // round gives 6, the ceiling 5
  EXPECT_EQ(hazard_level(41.0), 5);
}

// On the path 0–1–2–3 with the chord 1–3, two steps computed by hand from
// z_v(t) = ξ_v·t + z_v(0) + Σ_u λ_vu·z_u(t−1).
TEST(LinearSpread, TwoStepsOnAFourVertexGraphAsComputedByHand) {
  const Graph graph = graph_of(4, {{0, 1}, {1, 2}, {2, 3}, {1, 3}});
  const UndirectedAdjacency adjacency(graph);
  LinearSpreadDraws draws;
  draws.growth = {0.1, 0.2, 0.3, 0.4};
  draws.initial = {1, 2, 3, 1};
  draws.spread.assign(adjacency.slot_count(), 0);
  set_spread(adjacency, draws, 0, 1, 0.01);
  set_spread(adjacency, draws, 1, 2, 0.02);
  set_spread(adjacency, draws, 2, 3, 0.03);
  set_spread(adjacency, draws, 1, 3, 0.04);
  LinearSpread spread(adjacency, draws);
  EXPECT_EQ(spread.level(2), 3);

  spread.advance();
  // z0 = 0.1 + 1 + 0.01·2;  z1 = 0.2 + 2 + 0.01·1 + 0.02·3 + 0.04·1;  z2 = 0.3 + 3 + 0.02·2 + 0.03·1;
  // z3 = 0.4 + 1 + 0.04·2 + 0.03·3.
  const std::vector<double> one{1.12, 2.31, 3.37, 1.57};
  for (VertexIndex v = 0; v < 4; ++v) {
    EXPECT_NEAR(spread.z()[v], one[v], 1e-12) << v;
  }
  spread.advance();
  // z0 = 0.2 + 1 + 0.01·2.31;  z1 = 0.4 + 2 + 0.01·1.12 + 0.02·3.37 + 0.04·1.57;
  // z2 = 0.6 + 3 + 0.02·2.31 + 0.03·1.57;  z3 = 0.8 + 1 + 0.04·2.31 + 0.03·3.37.
  const std::vector<double> two{1.2231, 2.5414, 3.6933, 1.9935};
  for (VertexIndex v = 0; v < 4; ++v) {
    EXPECT_NEAR(spread.z()[v], two[v], 1e-12) << v;
  }
  EXPECT_EQ(spread.step(), 2u);
  EXPECT_EQ(spread.level(0), 1);
  EXPECT_EQ(spread.level(1), 3);
  EXPECT_EQ(spread.level(2), 4);
  EXPECT_EQ(spread.level(3), 2);
  EXPECT_FALSE(spread.settled());
}

HazardSpec spec_with_segments(std::vector<LinearSpreadParameters> segments) {
  HazardSpec spec;
  spec.model = HazardModel::linear_spread;
  spec.step = 10;
  spec.building = linear_spread_preset(HazardKind::smoke);
  spec.segment = std::move(segments);
  return spec;
}

TEST(LinearSpreadDraws, AreKeyedByRunAndVertexOrLinkAndSymmetricOnEachLink) {
  const Graph graph = graph_of(5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {1, 4}});
  const UndirectedAdjacency adjacency(graph);
  const HazardSpec spec = spec_with_segments({linear_spread_preset(HazardKind::smoke)});
  const std::vector<std::uint32_t> segments(5, 0);
  const std::vector<int> levels{1, 2, 3, 4, 5};
  const LinearSpreadDraws a = draw_linear_spread(spec, adjacency, segments, levels, 7, 3);
  const LinearSpreadDraws again = draw_linear_spread(spec, adjacency, segments, levels, 7, 3);
  const LinearSpreadDraws other = draw_linear_spread(spec, adjacency, segments, levels, 7, 4);
  EXPECT_EQ(a.growth, again.growth);
  EXPECT_EQ(a.spread, again.spread);
  EXPECT_NE(a.growth, other.growth);
  EXPECT_EQ(a.initial, std::vector<double>({1, 2, 3, 4, 5})); // no segment sets `initial`
  for (VertexIndex v = 0; v < 5; ++v) {
    for (std::uint32_t slot = adjacency.first(v); slot < adjacency.first(v + 1); ++slot) {
      EXPECT_EQ(a.spread[slot], a.spread[adjacency.reverse(slot)]);
    }
  }
}

TEST(LinearSpreadDraws, FollowTheSmokePresetsDistributions) {
  const std::size_t n = 20000;
  std::vector<std::pair<int, int>> path;
  for (std::size_t v = 0; v + 1 < n; ++v) {
    path.emplace_back(static_cast<int>(v), static_cast<int>(v + 1));
  }
  const Graph graph = graph_of(n, path);
  const UndirectedAdjacency adjacency(graph);
  const HazardSpec spec = spec_with_segments({linear_spread_preset(HazardKind::smoke)});
  const LinearSpreadDraws draws =
      draw_linear_spread(spec, adjacency, std::vector<std::uint32_t>(n, 0), std::vector<int>(n, 1), 11, 0);
  const auto mean_and_sd = [](const std::vector<double>& values) {
    const double mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
    double square = 0;
    for (double x : values) {
      square += (x - mean) * (x - mean);
    }
    return std::pair{mean, std::sqrt(square / static_cast<double>(values.size() - 1))};
  };
  const auto [growth_mean, growth_sd] = mean_and_sd(draws.growth);
  EXPECT_NEAR(growth_mean, 0.3, 5 * 0.1 / std::sqrt(static_cast<double>(n)));
  EXPECT_NEAR(growth_sd, 0.1, 0.005);
  const auto [spread_mean, spread_sd] = mean_and_sd(draws.spread); // each link twice: n − 1 draws
  EXPECT_NEAR(spread_mean, 0.02, 5 * 0.005 / std::sqrt(static_cast<double>(n - 1)));
  EXPECT_NEAR(spread_sd, 0.005, 0.0003);
  EXPECT_EQ(linear_spread_preset(HazardKind::fire).growth_mean, 0.2);
  EXPECT_EQ(linear_spread_preset(HazardKind::fire).growth_sd, 0.05);
}

// A segment with no growth and no spread stays as it started, even beside a fire: its boundary
// links take its (tighter) spread distribution.
TEST(LinearSpreadDraws, ASealedSegmentStaysIntact) {
  const Graph graph = graph_of(4, {{0, 1}, {1, 2}, {2, 3}});
  const UndirectedAdjacency adjacency(graph);
  LinearSpreadParameters sealed{0, 0, 0, 0, 1};
  LinearSpreadParameters burning = linear_spread_preset(HazardKind::fire);
  burning.initial = 5;
  const HazardSpec spec = spec_with_segments({sealed, burning});
  LinearSpread spread(adjacency,
                      draw_linear_spread(spec, adjacency, std::vector<std::uint32_t>{0, 0, 1, 1},
                                         std::vector<int>{1, 1, 1, 1}, 3, 0));
  for (int t = 0; t < 200; ++t) {
    spread.advance();
  }
  EXPECT_EQ(spread.z()[0], 1.0);
  EXPECT_EQ(spread.z()[1], 1.0);
  EXPECT_EQ(spread.level(3), 5);
}

TEST(LinearSpread, HasSettledOnceEveryLevelIsFiveAndNothingCanDecrease) {
  const Graph graph = graph_of(3, {{0, 1}, {1, 2}});
  const UndirectedAdjacency adjacency(graph);
  LinearSpreadDraws draws{{1, 1, 1}, std::vector<double>(adjacency.slot_count(), 0.1), {4, 3, 1}};
  LinearSpread spread(adjacency, draws);
  int steps = 0;
  while (!spread.settled() && steps < 100) {
    spread.advance();
    ++steps;
  }
  EXPECT_TRUE(spread.settled());
  EXPECT_EQ(spread.level(2), 5);
  draws.growth[1] = -0.01; // a negative rate: z may fall, so the trajectory never counts as settled
  LinearSpread falling(adjacency, draws);
  for (int t = 0; t < 100; ++t) {
    falling.advance();
  }
  EXPECT_FALSE(falling.settled());
}

// Spread coefficients at the bounds' extreme (λ = 10⁴ on every link of a 4-clique) would overflow z
// to ±∞ within a hundred steps, and inf − inf is NaN, which no level can be: z saturates at ±10¹²
// instead, and the levels stay defined.
TEST(LinearSpread, ZSaturatesInsteadOfOverflowing) {
  const Graph graph = graph_of(4, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}});
  const UndirectedAdjacency adjacency(graph);
  LinearSpreadDraws draws;
  draws.growth = {1e4, -1e4, 1e4, -1e4};
  draws.initial = {1, 2, 3, 4};
  draws.spread.assign(adjacency.slot_count(), 1e4);
  set_spread(adjacency, draws, 0, 1, -1e4); // mixed signs: the sums would meet +∞ and −∞
  LinearSpread spread(adjacency, draws);
  for (int step = 0; step < 1000; ++step) {
    spread.advance();
    for (VertexIndex v = 0; v < 4; ++v) {
      ASSERT_TRUE(std::isfinite(spread.z()[v])) << "step " << step << ", vertex " << v;
      ASSERT_LE(std::abs(spread.z()[v]), kZLimit);
      ASSERT_GE(spread.level(v), 1);
      ASSERT_LE(spread.level(v), 5);
    }
  }
}

} // namespace
} // namespace hazsim
