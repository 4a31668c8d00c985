// Which map a cache was built for (map/graph_identity.hpp): the same object matches; a copy, a
// moved-to graph, an assigned one and a new graph at a destroyed one's address do not.

#include "hazsim/map/graph_identity.hpp"
#include "hazsim/map/map_generators.hpp"

#include <gtest/gtest.h>

#include <optional>

namespace hazsim {
namespace {

TEST(GraphIdentity, OnlyTheSameObjectUnchangedMatches) {
  Graph graph = grid_map(GridSpec{2, 3, 1.0});
  GraphIdentity identity;
  EXPECT_FALSE(identity.matches(graph));
  identity.remember(graph);
  EXPECT_TRUE(identity.matches(graph));
  const Graph copy = graph;
  EXPECT_FALSE(identity.matches(copy));
  graph = grid_map(GridSpec{2, 3, 1.0}); // the same content, assigned: another map at the same address
  EXPECT_FALSE(identity.matches(graph));
  EXPECT_NE(copy.serial(), graph.serial());

  std::optional<Graph> slot;
  slot.emplace(grid_map(GridSpec{3, 3, 1.0}));
  identity.remember(*slot);
  const Graph* address = &*slot;
  slot.reset();
  slot.emplace(grid_map(GridSpec{3, 3, 1.0})); // very likely the same address
  ASSERT_EQ(&*slot, address);
  EXPECT_FALSE(identity.matches(*slot));
}

} // namespace
} // namespace hazsim
