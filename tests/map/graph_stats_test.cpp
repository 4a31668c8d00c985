// Map statistics (map/graph_stats.hpp), as `hazsim map info` prints them: components, degrees,
// diameters, and strong connectivity, which on a directed map needs every vertex to reach every
// other along the arcs, not only along the links.

#include "hazsim/map/graph_stats.hpp"
#include "hazsim/map/map_formats.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

TEST(GraphStats, CountsComponentsAndDiameter) {
  const Graph graph = parse_node_link(R"({"nodes": [{"id": 1}, {"id": 2}, {"id": 3}, {"id": 4}, {"id": 5}],
      "links": [{"source": 1, "target": 2, "length": 2}, {"source": 2, "target": 3, "length": 0.5},
                {"source": 4, "target": 5}]})",
                                      "m.json");
  const GraphStats stats = compute_graph_stats(graph);
  EXPECT_EQ(stats.components, 2u);
  EXPECT_EQ(stats.largest_component, 3u);
  EXPECT_FALSE(stats.strongly_connected);
  EXPECT_EQ(stats.hop_diameter, 2u);
  EXPECT_DOUBLE_EQ(stats.length_diameter, 2.5);
  EXPECT_EQ(stats.min_out_degree, 1u);
  EXPECT_EQ(stats.max_out_degree, 2u);
  EXPECT_THAT(graph_stats_text(stats, graph), HasSubstr("components          2 (largest: 3 vertices)"));
}

// a → b only: b reaches nothing, so the map is weakly but not strongly connected.
TEST(GraphStats, ADirectedMapIsStronglyConnectedOnlyWhenEveryVertexReachesEveryOther) {
  const auto stats_of = [](const std::string& links) {
    return compute_graph_stats(parse_node_link(R"({"directed": true, "nodes": [{"id": "a"}, {"id": "b"}, {"id": "c"}],
        "links": )" + links + "}",
                                               "m.json"));
  };
  const GraphStats one_way = stats_of(R"([{"source": "a", "target": "b"}, {"source": "b", "target": "c"}])");
  EXPECT_EQ(one_way.components, 1u);
  EXPECT_FALSE(one_way.strongly_connected) << "c reaches neither a nor b";
  const GraphStats into_the_first = stats_of(R"([{"source": "b", "target": "a"}, {"source": "c", "target": "a"}])");
  EXPECT_FALSE(into_the_first.strongly_connected) << "every vertex reaches a, a reaches nothing";
  const GraphStats cycle = stats_of(R"([{"source": "a", "target": "b"}, {"source": "b", "target": "c"},
                                        {"source": "c", "target": "a"}])");
  EXPECT_TRUE(cycle.strongly_connected);
}

// The two-vertex map with the single arc a → b, through the command line.
TEST(GraphStats, MapInfoSaysATwoVertexOneArcMapIsNotStronglyConnected) {
  testing::TempDir dir;
  testing::write_text(dir / "arc.json", R"({"directed": true, "nodes": [{"id": "a", "exit": true}, {"id": "b"}],
      "links": [{"source": "a", "target": "b"}]})");
  const ProcessResult text = testing::run_hazsim({"map", "info", (dir / "arc.json").string()});
  ASSERT_EQ(text.exit_status, 0) << text.standard_error;
  EXPECT_THAT(text.standard_output, HasSubstr("strongly connected  no"));
  const ProcessResult json = testing::run_hazsim({"map", "info", (dir / "arc.json").string(), "--json"});
  ASSERT_EQ(json.exit_status, 0) << json.standard_error;
  EXPECT_EQ(nlohmann::json::parse(json.standard_output).at("strongly_connected"), false);
}

} // namespace
} // namespace hazsim
