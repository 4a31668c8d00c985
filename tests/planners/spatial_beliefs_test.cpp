// Spreading beliefs: exact on forests (against enumeration), the one-arc case by hand, no spread
// at coupling 0, convergence on cycles.

#include "hazsim/planners/spatial_beliefs.hpp"

#include "hazsim/map/map_formats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace hazsim {
namespace {

Graph chain_with_branch() {
  // 0 - 1 - 2 - 3, and 1 - 4: a tree.
  return parse_node_link(
      R"({"directed": false, "nodes": [{"id": "0"}, {"id": "1"}, {"id": "2"}, {"id": "3"}, {"id": "4", "exit": true}],
          "links": [{"source": "0", "target": "1"}, {"source": "1", "target": "2"}, {"source": "2", "target": "3"},
                    {"source": "1", "target": "4"}]})",
      "tree.json");
}

double psi(double lambda, const DangerPmf& prior, int a, int b) {
  return (a == b ? lambda / prior[a] : 0.0) + (1 - lambda);
}

TEST(SpatialBeliefs, OnATreeTheMarginalsAreThoseOfTheFieldByEnumeration) {
  const Graph graph = chain_with_branch();
  const double lambda = 0.6;
  const DangerPmf prior{0.4, 0.25, 0.15, 0.12, 0.08};
  // Observed: 0 (probably level 4) and 3 (surely level 1); unobserved 1, 2, 4.
  const std::vector<DangerPmf> beliefs{{0.05, 0.05, 0.1, 0.7, 0.1}, prior, prior, {1, 0, 0, 0, 0}, prior};
  const std::vector<std::uint8_t> observed{1, 0, 0, 1, 0};
  SpatialBeliefs spatial(SpatialBeliefSettings{lambda, 50, 1e-13});
  const auto spread = spatial.spread(graph, beliefs, observed, prior);

  // The field over (d1, d2, d4): Π P(d) · ψ(d1, d2) ψ(d1, d4) · e0(d1) e3(d2), with eo(d) = Σ_a b_o(a) ψ(a, d).
  const auto evidence = [&](const DangerPmf& b, int d) {
    double e = 0;
    for (int a = 0; a < kDangerLevels; ++a) {
      e += b[a] * psi(lambda, prior, a, d);
    }
    return e;
  };
  std::vector<DangerPmf> exact(3, DangerPmf{});
  double total = 0;
  for (int d1 = 0; d1 < 5; ++d1) {
    for (int d2 = 0; d2 < 5; ++d2) {
      for (int d4 = 0; d4 < 5; ++d4) {
        const double weight = prior[d1] * prior[d2] * prior[d4] * psi(lambda, prior, d1, d2) *
                              psi(lambda, prior, d1, d4) * evidence(beliefs[0], d1) * evidence(beliefs[3], d2);
        exact[0][d1] += weight;
        exact[1][d2] += weight;
        exact[2][d4] += weight;
        total += weight;
      }
    }
  }
  const VertexIndex unobserved[] = {1, 2, 4};
  for (int k = 0; k < 3; ++k) {
    for (int a = 0; a < kDangerLevels; ++a) {
      EXPECT_NEAR(spread[unobserved[k]][a], exact[k][a] / total, 1e-10) << "vertex " << unobserved[k] << ", level " << a + 1;
    }
  }
  EXPECT_EQ(spread[0], beliefs[0]); // observed vertices keep the team's beliefs
  EXPECT_EQ(spread[3], beliefs[3]);
}

TEST(SpatialBeliefs, ANeighbourOfAVertexSeenAtLevelFiveSharesItWithProbabilityLambda) {
  const Graph graph = parse_node_link(
      R"({"directed": false, "nodes": [{"id": "o"}, {"id": "u", "exit": true}], "links": [{"source": "o", "target": "u"}]})",
      "pair.json");
  const DangerPmf uniform{0.2, 0.2, 0.2, 0.2, 0.2};
  const std::vector<DangerPmf> beliefs{{0, 0, 0, 0, 1}, uniform};
  const std::vector<std::uint8_t> observed{1, 0};
  SpatialBeliefs spatial(SpatialBeliefSettings{0.5});
  // By hand: P(d_u = a) = λ [a = 5] + (1 − λ) · 0.2 = 0.1 for a < 5, 0.6 for a = 5.
  const auto spread = spatial.spread(graph, beliefs, observed, uniform);
  const DangerPmf expected{0.1, 0.1, 0.1, 0.1, 0.6};
  for (int a = 0; a < kDangerLevels; ++a) {
    EXPECT_NEAR(spread[1][a], expected[a], 1e-12);
  }
}

TEST(SpatialBeliefs, WithoutCouplingEveryUnobservedVertexKeepsThePrior) {
  const Graph graph = chain_with_branch();
  const DangerPmf prior{0.4, 0.25, 0.15, 0.12, 0.08};
  const std::vector<DangerPmf> beliefs{{0, 0, 0, 0, 1}, {1, 0, 0, 0, 0}, prior, {0, 0, 0, 0, 1}, prior};
  const std::vector<std::uint8_t> observed{1, 0, 0, 1, 0};
  SpatialBeliefs spatial(SpatialBeliefSettings{0});
  const auto spread = spatial.spread(graph, beliefs, observed, prior);
  EXPECT_EQ(spread[1], prior); // the stale belief of an unobserved vertex is replaced by the prior
  EXPECT_EQ(spread[2], prior);
  EXPECT_EQ(spread[0], beliefs[0]);
}

TEST(SpatialBeliefs, OnAGridWithCyclesItConvergesAndTheEffectFadesWithDistance) {
  // A 5 × 5 grid; the corner (0, 0) observed at level 5, nothing else observed.
  std::string nodes, links;
  const auto id = [](int r, int c) { return std::to_string(5 * r + c); };
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      nodes += std::string(nodes.empty() ? "" : ", ") + R"({"id": ")" + id(r, c) + "\"" +
               (r == 4 && c == 4 ? R"(, "exit": true})" : "}");
      if (c + 1 < 5) {
        links += std::string(links.empty() ? "" : ", ") + R"({"source": ")" + id(r, c) + R"(", "target": ")" + id(r, c + 1) + "\"}";
      }
      if (r + 1 < 5) {
        links += std::string(links.empty() ? "" : ", ") + R"({"source": ")" + id(r, c) + R"(", "target": ")" + id(r + 1, c) + "\"}";
      }
    }
  }
  const Graph graph = parse_node_link(R"({"directed": false, "nodes": [)" + nodes + R"(], "links": [)" + links + "]}", "grid.json");
  const DangerPmf uniform{0.2, 0.2, 0.2, 0.2, 0.2};
  std::vector<DangerPmf> beliefs(25, uniform);
  beliefs[0] = {0, 0, 0, 0, 1};
  std::vector<std::uint8_t> observed(25, 0);
  observed[0] = 1;
  SpatialBeliefs spatial(SpatialBeliefSettings{0.5, 200, 1e-12});
  const auto spread = spatial.spread(graph, beliefs, observed, uniform);
  EXPECT_LT(spatial.last_sweeps(), 200u);
  // Level 5 is likelier next to the corner than two arcs away, and there than at the far corner.
  EXPECT_GT(spread[1][4], spread[2][4]);
  EXPECT_GT(spread[2][4], spread[24][4]);
  EXPECT_GT(spread[24][4], 0.2 - 1e-12);
  EXPECT_NEAR(spread[1][4], spread[5][4], 1e-12); // the grid's symmetry about its diagonal
}

TEST(SpatialBeliefs, RefusesACouplingOutsideZeroToOne) {
  EXPECT_THROW(SpatialBeliefs(SpatialBeliefSettings{1.0}), std::invalid_argument);
  EXPECT_THROW(SpatialBeliefs(SpatialBeliefSettings{-0.1}), std::invalid_argument);
  EXPECT_THROW(SpatialBeliefs(SpatialBeliefSettings{0.5, 0}), std::invalid_argument);
}

} // namespace
} // namespace hazsim
