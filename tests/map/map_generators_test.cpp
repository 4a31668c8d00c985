// Generated maps (`hazsim map generate grid` and `building`): counts, positions, lengths, the
// exits, the centre vertex, floors and stairs, the seed's draws and the refused specifications.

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

TEST(BuildingMap, FloorsCorridorsRoomsAndStairwells) {
  const BuildingSpec spec{3, 8, 20261225, 0};
  const Graph graph = building_map(spec);
  const std::size_t corridor = 8 / 2 + 2;
  EXPECT_EQ(graph.vertex_count(), 3 * (corridor + 8) + 1); // the entrance last
  const GraphStats stats = compute_graph_stats(graph);
  EXPECT_EQ(stats.floors, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(stats.stairs, 4u); // two stairwells, two flights each
  EXPECT_EQ(stats.elevators, 0u);
  EXPECT_EQ(stats.components, 1u);
  // Exits: the two ground-floor landings and the entrance, all on floor 0.
  ASSERT_EQ(graph.exits().size(), 3u);
  for (VertexIndex e : graph.exits()) {
    EXPECT_EQ(graph.vertex(e).floor, 0) << e;
  }
  EXPECT_EQ(graph.vertex(graph.exits().back()).room, "F0 entrance");
  // Stairs join the same landing of consecutive floors, 8 m long; every other link stays on its floor.
  for (const Link& link : graph.links()) {
    const int a = *graph.vertex(link.source).floor;
    const int b = *graph.vertex(link.target).floor;
    if (link.kind == LinkKind::stairs) {
      EXPECT_EQ(std::abs(a - b), 1);
      EXPECT_EQ(link.length, 8.0);
      EXPECT_NE(graph.vertex(link.source).room.find("stairs"), std::string::npos);
    } else {
      EXPECT_EQ(a, b);
      EXPECT_FALSE(link.length.has_value()); // Euclidean on the floor
    }
  }
  // Room 5 of floor 2: south side (odd), off corridor vertex 1 + 5/2 = 3, 3 to 7 m deep.
  const Vertex& room = graph.vertex(building_room(spec, 2, 5));
  EXPECT_EQ(room.room, "F2 room 5");
  EXPECT_EQ(room.floor, 2);
  EXPECT_DOUBLE_EQ(room.x, 3 * 4.0);
  EXPECT_LE(room.y, -3.0);
  EXPECT_GE(room.y, -7.0);
}

TEST(BuildingMap, TheSeedDrawsDepthsAndDoorsAndNothingElse) {
  const Graph a = building_map({2, 12, 1, 0});
  const Graph b = building_map({2, 12, 1, 0});
  const Graph c = building_map({2, 12, 2, 0});
  EXPECT_EQ(node_link_json(a, "b"), node_link_json(b, "b"));
  EXPECT_NE(node_link_json(a, "b"), node_link_json(c, "b"));
  EXPECT_EQ(a.vertex_count(), c.vertex_count());
  EXPECT_EQ(a.exits(), c.exits());
}

TEST(BuildingMap, AnElevatorLinksLobbiesByTime) {
  const Graph graph = building_map({4, 3, 9, 15});
  const GraphStats stats = compute_graph_stats(graph);
  EXPECT_EQ(stats.elevators, 3u);
  EXPECT_EQ(stats.timed_links, 3u);
  for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
    const Arc& arc = graph.arc(a);
    if (graph.vertex(arc.source).room.find("elevator") != std::string::npos &&
        graph.vertex(arc.target).room.find("elevator") != std::string::npos) {
      EXPECT_EQ(graph.arc_time(a, 1.0), 15.0); // whatever the walking speed
      EXPECT_EQ(graph.arc_time(a, 3.0), 15.0);
      EXPECT_EQ(graph.planning_length(a, 2.0), 30.0);
    } else {
      EXPECT_EQ(graph.arc_time(a, 2.0), arc.length / 2.0);
      EXPECT_EQ(graph.planning_length(a, 2.0), arc.length);
    }
  }
}

TEST(BuildingMap, RefusesBadSpecifications) {
  EXPECT_THROW(building_map({0, 5, 1, 0}), UsageError);
  EXPECT_THROW(building_map({201, 5, 1, 0}), UsageError);
  EXPECT_THROW(building_map({2, 0, 1, 0}), UsageError);
  EXPECT_THROW(building_map({2, 10'001, 1, 0}), UsageError);
  EXPECT_THROW(building_map({2, 5, 1, -1}), UsageError);
  EXPECT_THROW(building_map({2, 5, 1, std::numeric_limits<double>::infinity()}), UsageError);
  EXPECT_NO_THROW(building_map({1, 1, 1, 0})); // one floor, one room
}

} // namespace
} // namespace hazsim
