// Generated maps (`hazsim map generate grid`): counts, positions, lengths, the border exits, the
// centre vertex and the refused specifications.

#include "hazsim/core/error.hpp"
#include "hazsim/map/graph_stats.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/map_formats.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace hazsim {
namespace {

bool on_border(const Vertex& vertex, const GridSpec& spec) {
  const double last_x = (spec.columns - 1) * spec.spacing;
  const double last_y = (spec.rows - 1) * spec.spacing;
  return vertex.x == 0 || vertex.y == 0 || vertex.x == last_x || vertex.y == last_y;
}

TEST(GridMap, CountsPositionsAndLengths) {
  const GridSpec spec{4, 7, 2.5};
  const Graph graph = grid_map(spec);
  EXPECT_EQ(graph.vertex_count(), 28u);
  EXPECT_EQ(graph.links().size(), 4u * 6 + 3u * 7); // horizontal + vertical
  EXPECT_EQ(graph.arc_count(), 2 * graph.links().size());
  EXPECT_FALSE(graph.directed());
  const Vertex& v = graph.vertex(2 * 7 + 5);
  EXPECT_EQ(v.id, "19");
  EXPECT_TRUE(v.integer_id);
  EXPECT_DOUBLE_EQ(v.x, 5 * 2.5);
  EXPECT_DOUBLE_EQ(v.y, 2 * 2.5);
  for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
    EXPECT_DOUBLE_EQ(graph.arc(a).length, 2.5);
  }
  const GraphStats stats = compute_graph_stats(graph);
  EXPECT_EQ(stats.components, 1u);
}

TEST(GridMap, FourExitsInTheMiddleOfTheOuterWalls) {
  const GridSpec spec{5, 6, 1};
  const Graph graph = grid_map(spec);
  ASSERT_EQ(graph.exits().size(), 4u);
  // Row 0 and row 4 at column 3; column 0 and column 5 at row 2.
  EXPECT_EQ(graph.exits(), (std::vector<VertexIndex>{3, 2 * 6, 2 * 6 + 5, 4 * 6 + 3}));
  for (VertexIndex exit : graph.exits()) {
    EXPECT_TRUE(on_border(graph.vertex(exit), spec)) << exit;
  }
  EXPECT_EQ(grid_centre(spec), 2u * 6 + 3);
  EXPECT_FALSE(graph.is_exit(grid_centre(spec)));
}

TEST(GridMap, DegenerateGridsHaveFewerDoors) {
  EXPECT_EQ(grid_map({1, 1, 1}).exits(), (std::vector<VertexIndex>{0}));
  EXPECT_EQ(grid_map({1, 5, 1}).exits(), (std::vector<VertexIndex>{0, 2, 4}));
  EXPECT_EQ(grid_map({1, 5, 1}).links().size(), 4u);
}

TEST(GridMap, ExportReadsBackAsTheSameGrid) {
  const Graph graph = grid_map({3, 3, 1});
  const Graph again = parse_node_link(node_link_json(graph, "grid"), "grid.json");
  ASSERT_EQ(again.vertex_count(), graph.vertex_count());
  EXPECT_EQ(again.arc_count(), graph.arc_count());
  EXPECT_EQ(again.exits(), graph.exits());
}

TEST(GridMap, RefusesBadSpecifications) {
  EXPECT_THROW(grid_map({0, 5, 1}), UsageError);
  EXPECT_THROW(grid_map({5, 0, 1}), UsageError);
  EXPECT_THROW(grid_map({10'000, 1'001, 1}), UsageError); // above kMaxGridVertices
  EXPECT_THROW(grid_map({3, 3, 0}), UsageError);
  EXPECT_THROW(grid_map({3, 3, -1}), UsageError);
  EXPECT_THROW(grid_map({3, 3, std::numeric_limits<double>::quiet_NaN()}), UsageError);
  EXPECT_THROW(grid_map({3, 3, 1e12}), UsageError); // the far corner lies beyond kMaxMapCoordinate
}

} // namespace
} // namespace hazsim
