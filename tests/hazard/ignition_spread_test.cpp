// The ignition-spread hazard: ignition times as the earliest arrival over the delays, computed by
// hand; the level changes of the growth schedule by hand; on a path from one ignition with
// exponential delays of rate r, the ignition time at hop k follows Erlang(k, r) (Kolmogorov–Smirnov
// over 10⁴ runs); lognormal delays; a boundary link's slower side; ignitions drawn from a segment.
#include "hazsim/hazard/ignition_spread.hpp"

#include "hazsim/map/graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace hazsim {
namespace {

// Vertices "0", "1", …; links (a, b, length).
Graph graph_of(std::size_t vertices, const std::vector<std::tuple<int, int, double>>& links) {
  GraphBuilder builder("test", false);
  for (std::size_t v = 0; v < vertices; ++v) {
    Vertex vertex;
    vertex.id = std::to_string(v);
    builder.add_vertex(vertex, "test");
  }
  for (const auto& [a, b, length] : links) {
    builder.add_link(std::to_string(a), std::to_string(b), length, "test");
  }
  builder.set_exit("0", true, "test");
  return std::move(builder).build();
}

HazardSpec ignition_spec(SpreadDelay delay, SpreadDelayParameters parameters, std::vector<VertexIndex> ignitions,
                         std::size_t segments = 1) {
  HazardSpec spec;
  spec.model = HazardModel::ignition_spread;
  spec.ignition.delay = delay;
  spec.ignition.building = parameters;
  spec.ignition.segment.assign(segments, parameters);
  spec.ignition.ignitions = std::move(ignitions);
  return spec;
}

// The delay of the slot from a to b.
double delay_of(const UndirectedAdjacency& adjacency, const IgnitionSpreadDraws& draws, VertexIndex a, VertexIndex b) {
  for (std::uint32_t slot = adjacency.first(a); slot < adjacency.first(a + 1); ++slot) {
    if (adjacency.neighbour(slot) == b) {
      return draws.delay[slot];
    }
  }
  ADD_FAILURE() << a << " and " << b << " are not neighbours";
  return 0;
}

// 0–1 (2 m), 1–2 (3 m), 0–3 (10 m), 3–2 (1 m); fire spreads at 0.5 m/s from 0. By hand: 1 burns
// at 4 s, 2 at 4 + 6 = 10 s, 3 at min(20, 10 + 2) = 12 s.
TEST(IgnitionSpread, AVertexIgnitesWhenTheFirstBurningNeighbourReachesIt) {
  const Graph graph = graph_of(4, {{0, 1, 2.0}, {1, 2, 3.0}, {0, 3, 10.0}, {3, 2, 1.0}});
  const UndirectedAdjacency adjacency(graph);
  SpreadDelayParameters speed;
  speed.speed = 0.5;
  const std::vector<std::uint32_t> segments(4, 0);
  const IgnitionSpreadDraws draws =
      draw_ignition_spread(ignition_spec(SpreadDelay::speed, speed, {0}), graph, adjacency, segments, {}, 1, 0);
  EXPECT_EQ(draws.ignitions, std::vector<VertexIndex>{0});
  EXPECT_EQ(draws.ignition, (std::vector<double>{0, 4, 10, 12}));
  EXPECT_EQ(delay_of(adjacency, draws, 0, 3), 20.0);
  EXPECT_EQ(delay_of(adjacency, draws, 3, 0), 20.0);
  EXPECT_EQ(delay_of(adjacency, draws, 2, 3), 2.0);
}

// The same graph with the schedule 0 s → 3, 5 s → 4, 8 s → 5; vertex 3 starts at level 5, so the
// fire never changes it. Every change by hand, in time order, cut at 16 s.
TEST(IgnitionSpread, TheGrowthScheduleGivesEachBurningVertexsChangesNeverBelowItsStart) {
  const Graph graph = graph_of(4, {{0, 1, 2.0}, {1, 2, 3.0}, {0, 3, 10.0}, {3, 2, 1.0}});
  const UndirectedAdjacency adjacency(graph);
  SpreadDelayParameters speed;
  speed.speed = 0.5;
  HazardSpec spec = ignition_spec(SpreadDelay::speed, speed, {0});
  spec.ignition.stages = {{0, 3}, {5, 4}, {8, 5}};
  const std::vector<std::uint32_t> segments(4, 0);
  const IgnitionSpreadDraws draws = draw_ignition_spread(spec, graph, adjacency, segments, {}, 1, 0);
  std::vector<int> levels{1, 1, 1, 5};
  const std::vector<LevelChange> changes = ignition_spread_changes(spec.ignition, draws, levels, 16.0);
  EXPECT_EQ(levels, (std::vector<int>{3, 1, 1, 5})); // 0 burns from time 0: level 3 from the start
  std::vector<std::tuple<double, VertexIndex, int>> got;
  for (const LevelChange& change : changes) {
    got.emplace_back(change.time, change.vertex, change.level);
  }
  EXPECT_EQ(got, (std::vector<std::tuple<double, VertexIndex, int>>{
                     {4, 1, 3}, {5, 0, 4}, {8, 0, 5}, {9, 1, 4}, {10, 2, 3}, {12, 1, 5}, {15, 2, 4}}));
}

// P(Erlang(k, r) ≤ x) = 1 − Σ_{n<k} e^{−rx} (rx)ⁿ / n!.
double erlang_cdf(int k, double rate, double x) {
  double term = std::exp(-rate * x), sum = 0;
  for (int n = 0; n < k; ++n) {
    sum += term;
    term *= rate * x / (n + 1);
  }
  return 1 - sum;
}

// The Kolmogorov–Smirnov statistic of a sample against a CDF.
template <class Cdf> double ks_statistic(std::vector<double> sample, Cdf cdf) {
  std::sort(sample.begin(), sample.end());
  const double n = static_cast<double>(sample.size());
  double d = 0;
  for (std::size_t i = 0; i < sample.size(); ++i) {
    const double f = cdf(sample[i]);
    d = std::max({d, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
  }
  return d;
}

// The critical value of the one-sample KS test at α = 0.001 for n = 10⁴: 1.95 / √n.
constexpr std::size_t kRuns = 10000;
const double kCritical = 1.95 / std::sqrt(static_cast<double>(kRuns));

TEST(IgnitionSpread, OnAPathTheIgnitionAtHopKFollowsErlangKR) {
  const Graph graph = graph_of(6, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 5, 1.0}});
  const UndirectedAdjacency adjacency(graph);
  SpreadDelayParameters exponential;
  exponential.rate = 0.1;
  const HazardSpec spec = ignition_spec(SpreadDelay::exponential, exponential, {0});
  const std::vector<std::uint32_t> segments(6, 0);
  std::vector<std::vector<double>> at_hop(6);
  for (std::uint64_t run = 0; run < kRuns; ++run) {
    const IgnitionSpreadDraws draws = draw_ignition_spread(spec, graph, adjacency, segments, {}, 2026, run);
    for (VertexIndex k = 1; k < 6; ++k) {
      at_hop[k].push_back(draws.ignition[k]);
    }
  }
  for (int k = 1; k < 6; ++k) {
    const double d = ks_statistic(at_hop[static_cast<std::size_t>(k)], [&](double x) { return erlang_cdf(k, 0.1, x); });
    EXPECT_LT(d, kCritical) << "hop " << k;
    // A wrong model is far off: the hop-k time against Erlang(k − 1, r) or Erlang(k + 1, r).
    EXPECT_GT(ks_statistic(at_hop[static_cast<std::size_t>(k)], [&](double x) { return erlang_cdf(k + 1, 0.1, x); }),
              5 * kCritical);
  }
}

// Lognormal delays: ln(delay) ~ N(ln median, σ²), one draw per direction.
TEST(IgnitionSpread, LognormalDelaysHaveTheirMedianAndSigma) {
  const Graph graph = graph_of(2, {{0, 1, 1.0}});
  const UndirectedAdjacency adjacency(graph);
  SpreadDelayParameters lognormal;
  lognormal.median = 30;
  lognormal.sigma = 0.4;
  const HazardSpec spec = ignition_spec(SpreadDelay::lognormal, lognormal, {0});
  const std::vector<std::uint32_t> segments(2, 0);
  std::vector<double> logs;
  std::size_t directions_differ = 0;
  for (std::uint64_t run = 0; run < kRuns; ++run) {
    const IgnitionSpreadDraws draws = draw_ignition_spread(spec, graph, adjacency, segments, {}, 5, run);
    logs.push_back(std::log(draws.ignition[1]));
    directions_differ += delay_of(adjacency, draws, 0, 1) != delay_of(adjacency, draws, 1, 0) ? 1 : 0;
  }
  const double d = ks_statistic(logs, [](double x) { return 0.5 * std::erfc(-(x - std::log(30.0)) / (0.4 * std::sqrt(2.0))); });
  EXPECT_LT(d, kCritical);
  EXPECT_EQ(directions_differ, kRuns); // each direction of a link draws its own delay
}

// Across two segments a link takes the slower side's delay: 0–1 inside segment 0 (1 m/s), 1–2
// across to segment 1 (0.25 m/s), whichever end is the source.
TEST(IgnitionSpread, ALinkBetweenSegmentsSpreadsAtTheSlowerSidesPace) {
  const Graph graph = graph_of(3, {{0, 1, 2.0}, {1, 2, 2.0}});
  const UndirectedAdjacency adjacency(graph);
  SpreadDelayParameters fast, slow;
  fast.speed = 1.0;
  slow.speed = 0.25;
  HazardSpec spec = ignition_spec(SpreadDelay::speed, fast, {0}, 2);
  spec.ignition.segment[1] = slow;
  const std::vector<std::uint32_t> segments{0, 0, 1};
  const IgnitionSpreadDraws draws = draw_ignition_spread(spec, graph, adjacency, segments, {}, 1, 0);
  EXPECT_EQ(delay_of(adjacency, draws, 0, 1), 2.0);
  EXPECT_EQ(delay_of(adjacency, draws, 1, 2), 8.0);
  EXPECT_EQ(delay_of(adjacency, draws, 2, 1), 8.0);
  EXPECT_EQ(draws.ignition[2], 10.0);
}

// `ignition_count` vertices of the ignition segment, distinct, each equally likely; the same per
// run whatever else is drawn.
TEST(IgnitionSpread, IgnitionsDrawnFromASegmentAreDistinctAndUniform) {
  const Graph graph = graph_of(7, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 5, 1.0}, {5, 6, 1.0}});
  const UndirectedAdjacency adjacency(graph);
  SpreadDelayParameters exponential;
  exponential.rate = 1;
  HazardSpec spec = ignition_spec(SpreadDelay::exponential, exponential, {});
  spec.ignition.ignition_segment = 0;
  spec.ignition.ignition_count = 2;
  const std::vector<VertexIndex> pool{1, 2, 4, 5, 6};
  const std::vector<std::uint32_t> segments(7, 0);
  std::map<VertexIndex, int> count;
  constexpr int kDraws = 5000;
  for (std::uint64_t run = 0; run < kDraws; ++run) {
    const IgnitionSpreadDraws draws = draw_ignition_spread(spec, graph, adjacency, segments, pool, 9, run);
    ASSERT_EQ(draws.ignitions.size(), 2u);
    EXPECT_LT(draws.ignitions[0], draws.ignitions[1]); // distinct, in increasing index
    for (const VertexIndex v : draws.ignitions) {
      EXPECT_NE(std::find(pool.begin(), pool.end(), v), pool.end());
      EXPECT_EQ(draws.ignition[v], 0.0);
      ++count[v];
    }
    EXPECT_EQ(draw_ignition_spread(spec, graph, adjacency, segments, pool, 9, run).ignitions, draws.ignitions);
  }
  for (const VertexIndex v : pool) { // 2/5 of the runs each: 2000 ± 4 sd (sd ≈ 35)
    EXPECT_NEAR(count[v], kDraws * 2 / 5, 140) << "vertex " << v;
  }
}

} // namespace
} // namespace hazsim
