// Maps: the graph builder's checks, the authors' text format, node-link JSON and its errors.

#include "hazsim/core/error.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/map/graph_stats.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/core/paths.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::TempDir;
using testing::write_text;
using testing::input_error_message;


std::string node_link_error(const std::string& text) {
  return input_error_message([&] { parse_node_link(text, "m.json"); });
}

Graph diamond() { return parse_node_link(testing::diamond_map_json(), "diamond.json"); }

TEST(Graph, ArcsAreSortedAndUndirectedLinksGoBothWays) {
  const Graph graph = diamond();
  EXPECT_EQ(graph.vertex_count(), 5u);
  EXPECT_EQ(graph.links().size(), 5u);
  EXPECT_EQ(graph.arc_count(), 10u);
  const VertexIndex s = *graph.find("s");
  std::vector<std::string> targets;
  for (ArcIndex a : graph.out_arcs(s)) {
    targets.push_back(graph.vertex(graph.arc(a).target).id);
  }
  EXPECT_EQ(targets, (std::vector<std::string>{"a", "b", "d"})); // vertex order, not link order
  std::vector<std::string> sources;
  for (ArcIndex a : graph.in_arcs(*graph.find("e"))) {
    sources.push_back(graph.vertex(graph.arc(a).source).id);
  }
  EXPECT_EQ(sources, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(graph.exits(), std::vector<VertexIndex>{*graph.find("e")});
  EXPECT_TRUE(graph.find_arc(s, *graph.find("d")));
  EXPECT_FALSE(graph.find_arc(s, *graph.find("e")));
}

TEST(Graph, LengthIsGivenElseEuclideanElseOne) {
  const Graph graph = diamond();
  const Arc& sa = graph.arc(*graph.find_arc(*graph.find("s"), *graph.find("a")));
  EXPECT_DOUBLE_EQ(sa.length, std::sqrt(2.0));
  const Arc& sd = graph.arc(*graph.find_arc(*graph.find("s"), *graph.find("d")));
  EXPECT_DOUBLE_EQ(sd.length, 3.0); // given, although the points are 1 apart
  const Graph no_geometry = parse_node_link(R"({"nodes": [{"id": 1}, {"id": 2, "x": 5, "y": 5}],
                                                "links": [{"source": 1, "target": 2}]})",
                                            "m.json");
  EXPECT_DOUBLE_EQ(no_geometry.arc(0).length, 1.0);
}

TEST(Graph, DirectedMapsKeepOneArcPerLink) {
  const Graph graph = parse_node_link(R"({"directed": true, "nodes": [{"id": 1}, {"id": 2, "exit": true}],
                                          "links": [{"source": 1, "target": 2}, {"source": 2, "target": 1}]})",
                                      "m.json");
  EXPECT_EQ(graph.arc_count(), 2u);
  const Graph one_way = parse_node_link(R"({"directed": true, "nodes": [{"id": 1, "exit": true}, {"id": 2}],
                                          "links": [{"source": 1, "target": 2}]})",
                                        "m.json");
  const VertexIndex start = *one_way.find("2");
  EXPECT_THAT(input_error_message([&] { require_reachable_exit(one_way, std::span(&start, 1), "m.json", "start"); }),
              HasSubstr("m.json: start: no exit is reachable from the start '2'"));
}

TEST(Graph, LinksHaveAKindAndMayHaveATime) {
  // A directed map whose two links between 1 and 2 take different times: each arc keeps its own.
  const Graph graph = parse_node_link(R"({"directed": true, "nodes": [{"id": 1}, {"id": 2, "exit": true}, {"id": 3}],
      "links": [{"source": 2, "target": 1, "kind": "elevator", "time": 20},
                {"source": 1, "target": 2, "kind": "stairs", "time": 6, "length": 9},
                {"source": 3, "target": 1, "length": 4}]})", "m.json");
  ASSERT_TRUE(graph.has_link_times());
  ASSERT_TRUE(graph.has_link_kinds());
  const ArcIndex up = *graph.find_arc(*graph.find("1"), *graph.find("2"));
  const ArcIndex down = *graph.find_arc(*graph.find("2"), *graph.find("1"));
  const ArcIndex walk = *graph.find_arc(*graph.find("3"), *graph.find("1"));
  EXPECT_EQ(graph.arc(up).length, 9.0);
  EXPECT_EQ(graph.arc_time(up, 1.5), 6.0);
  EXPECT_EQ(graph.arc_time(down, 1.5), 20.0);
  EXPECT_EQ(graph.arc(down).length, 1.0); // no length, no coordinates: 1
  EXPECT_EQ(graph.arc_time(walk, 2.0), 2.0);
  EXPECT_EQ(graph.planning_length(down, 0.5), 10.0);
  EXPECT_EQ(graph.planning_length(walk, 0.5), 4.0);
  // Written back with its kinds and times.
  const std::string text = node_link_json(graph, "m");
  EXPECT_THAT(text, HasSubstr(R"("time": 20.0)"));
  EXPECT_THAT(text, HasSubstr(R"("kind": "elevator")"));
  const Graph plain = parse_node_link(R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 2}]})",
                                      "m.json");
  EXPECT_FALSE(plain.has_link_times());
  EXPECT_FALSE(plain.has_link_kinds());
  EXPECT_THAT(node_link_json(plain, "m"), Not(HasSubstr("kind")));
}

TEST(NodeLink, ErrorsNameTheFileAndTheElement) {
  const std::string two = R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 2, )";
  EXPECT_THAT(node_link_error(two + R"("time": -1}]})"), HasSubstr("m.json: links[0]: negative time -1"));
  EXPECT_THAT(node_link_error(two + R"("time": "5 s"}]})"), HasSubstr("links[0]: time must be a number, not string"));
  EXPECT_THAT(node_link_error(two + R"("time": 2e12}]})"), HasSubstr("links[0]: time 2e+12 is above 1e+12 s"));
  EXPECT_THAT(node_link_error(two + R"("kind": "lift", "time": 3}]})"),
              HasSubstr(R"(links[0]: kind must be "walk", "stairs" or "elevator", not "lift")"));
  EXPECT_THAT(node_link_error(two + R"("kind": 2, "time": 3}]})"), HasSubstr("kind must be"));
  EXPECT_THAT(node_link_error(two + R"("kind": "elevator"}]})"), HasSubstr("links[0]: an elevator link needs a 'time'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": 1}], "links": []})"),
              HasSubstr("m.json: nodes[1]: duplicate vertex id '1'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": "1"}], "links": []})"), HasSubstr("duplicate vertex id"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}], "links": [{"source": 1, "target": 9}]})"),
              HasSubstr("m.json: links[0]: unknown vertex id '9'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}], "links": [{"source": 1, "target": 1}]})"),
              HasSubstr("links[0]: self-loop at vertex '1'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": 2}],
                                  "links": [{"source": 1, "target": 2}, {"source": 2, "target": 1}]})"),
              HasSubstr("links[1]: duplicate link"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 2, "length": -1}]})"),
              HasSubstr("links[0]: negative length"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 2, "length": 1e300}]})"),
              HasSubstr("links[0]: length 1e+300 is above 1e+12 m"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1, "x": 0, "y": -2e12}], "links": []})"),
              HasSubstr("nodes[0]: vertex '1' lies at (0, -2e+12), beyond ±1e+12 m"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 2, "length": 1e999}]})"),
              HasSubstr("m.json: line 1, column 82: number 1e999 is not finite (it overflows a double)"));
  EXPECT_THAT(node_link_error("{\"nodes\": [{\"id\": 1,\n \"x\": -1e999, \"y\": 0}], \"links\": []}"),
              HasSubstr("line 2, column 7: number -1e999 is not finite"));
  EXPECT_THAT(node_link_error("{\"nodes\": [{\"id\": 1, \"x\": NaN, \"y\": 0}], \"links\": []}"),
              HasSubstr("m.json: line 1, column 27: non-finite number"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1, "x": 1}], "links": []})"), HasSubstr("only one of 'x' and 'y'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1.5}], "links": []})"),
              HasSubstr("nodes[0]: id must be an integer or a string, not number"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"x": 1, "y": 2}], "links": []})"), HasSubstr("nodes[0]: node without 'id'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1, "pos": [1, 2]}], "links": []})"),
              HasSubstr("nodes[0]: unknown node attribute 'pos'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 2, "weight": 2}]})"),
              HasSubstr("links[0]: unknown link attribute 'weight'"));
  EXPECT_THAT(node_link_error(R"({"nodes": [], "links": [], "colour": 1})"), HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(node_link_error(R"({"multigraph": true, "nodes": [], "links": []})"), HasSubstr("multigraphs are not supported"));
  EXPECT_THAT(node_link_error(R"({"nodes": [], "links": []})"), HasSubstr("m.json: the map has no vertices"));
  EXPECT_THAT(node_link_error(R"({"links": []})"), HasSubstr("m.json: nodes: missing or not an array"));
  EXPECT_THAT(node_link_error(R"([1, 2])"), HasSubstr("a node-link map is a JSON object"));
  EXPECT_THAT(node_link_error("{\"nodes\": [\n  {\"id\": 1},\n  {\"id\": 2,}\n]}"),
              HasSubstr("m.json: line 3, column 12: invalid JSON"));
  EXPECT_THAT(node_link_error(""), HasSubstr("invalid JSON"));
  EXPECT_THAT(node_link_error(R"({"nodes": [{"id": 1, "exit": "yes"}], "links": []})"),
              HasSubstr("exit must be true or false"));
}

TEST(NodeLink, ReadsNetworkxEdgesKeyAndAttributes) {
  const Graph graph = parse_node_link(R"({"directed": false, "multigraph": false, "graph": {"name": "x"},
      "nodes": [{"id": "hall", "floor": 1, "room": "H1"}, {"id": 7, "exit": true}],
      "edges": [{"source": "hall", "target": 7, "length": 2.5}]})",
                                      "m.json");
  EXPECT_EQ(graph.vertex(0).room, "H1");
  EXPECT_EQ(graph.vertex(0).floor, 1);
  EXPECT_TRUE(graph.vertex(1).integer_id);
  EXPECT_DOUBLE_EQ(graph.arc(0).length, 2.5);
}

TEST(NodeLink, ExportRoundTrips) {
  const Graph graph = parse_node_link(R"({"nodes": [{"id": "hall", "floor": 1, "room": "H1", "x": 0.1, "y": 1e-3},
      {"id": 7, "exit": true, "x": 3, "y": 4}, {"id": 8}], "links": [{"source": "hall", "target": 7},
      {"source": 7, "target": 8, "length": 1.25}]})",
                                      "m.json");
  const std::string exported = node_link_json(graph, "demo");
  const Graph again = parse_node_link(exported, "again.json");
  ASSERT_EQ(again.vertex_count(), graph.vertex_count());
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    EXPECT_EQ(again.vertex(v).id, graph.vertex(v).id);
    EXPECT_EQ(again.vertex(v).integer_id, graph.vertex(v).integer_id);
    EXPECT_EQ(again.vertex(v).x, graph.vertex(v).x);
    EXPECT_EQ(again.vertex(v).y, graph.vertex(v).y);
    EXPECT_EQ(again.vertex(v).exit, graph.vertex(v).exit);
    EXPECT_EQ(again.vertex(v).room, graph.vertex(v).room);
  }
  for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
    EXPECT_EQ(again.arc(a).length, graph.arc(a).length);
  }
  const auto document = nlohmann::json::parse(exported);
  EXPECT_EQ(document["nodes"][1]["id"], 7); // integers stay integers for NetworkX
  EXPECT_EQ(document["graph"]["name"], "demo");
  EXPECT_FALSE(document["links"][0].contains("length")); // derived lengths are not frozen
}

TEST(AuthorsFormat, ReadsTheSchoolGraph) {
  const auto root = paths::locate_data();
  ASSERT_TRUE(root) << "no data directory: run make setup";
  const auto directory = paths::school_graph_directory(root->directory);
  const Graph school = read_map(directory / "School_Image_VGraph_original.txt");
  EXPECT_EQ(school.vertex_count(), 53u);
  EXPECT_EQ(school.links().size(), 65u);
  const GraphStats stats = compute_graph_stats(school);
  EXPECT_EQ(stats.components, 1u);
  EXPECT_EQ(stats.min_out_degree, 1u);
  EXPECT_EQ(stats.max_out_degree, 4u);
  EXPECT_TRUE(stats.diameter_exact);
  EXPECT_EQ(stats.hop_diameter, 24u);
  EXPECT_TRUE(school.vertex(*school.find("7")).has_position);
  EXPECT_DOUBLE_EQ(school.vertex(*school.find("7")).x, 8.45);
}

struct AuthorsFiles {
  TempDir dir;
  std::filesystem::path vertices = dir / "X_VGraph.txt";
  std::filesystem::path edges = dir / "X_EGraph.txt";
  std::string read(const std::string& vertex_text, const std::string& edge_text) {
    write_text(vertices, vertex_text);
    write_text(edges, edge_text);
    return input_error_message([&] { read_map(vertices); });
  }
};

TEST(AuthorsFormat, ErrorsNameFileAndLine) {
  const std::string good_vertices = "title\nID X Y\n1 0 0\n2 1 0\n";
  const std::string good_edges = "title\nID v1 v2\n1 1 2\n";
  AuthorsFiles files;
  EXPECT_THAT(files.read("title\nID X Y\n1 0 0\n2 zero 0\n", good_edges), HasSubstr("X_VGraph.txt: line 4: x 'zero' is not a number"));
  EXPECT_THAT(files.read("title\nID X Y\n1 0 nan\n", good_edges), HasSubstr("line 3: y is not finite"));
  EXPECT_THAT(files.read("title\nID X Y\n1 0 0\n1 2 2\n", good_edges), HasSubstr("line 4: duplicate vertex id '1'"));
  EXPECT_THAT(files.read("title\nID X Y\n1 0\n", good_edges), HasSubstr("line 3: expected 3 fields, found 2"));
  EXPECT_THAT(files.read("title\nName X Y\n1 0 0\n", good_edges), HasSubstr("line 2: expected the column line 'ID X Y'"));
  EXPECT_THAT(files.read("", good_edges), HasSubstr("X_VGraph.txt: empty or truncated"));
  EXPECT_THAT(files.read("title\nID X Y\n1.5 0 0\n", good_edges), HasSubstr("vertex id '1.5' is not an integer"));
  EXPECT_THAT(files.read(good_vertices, "title\nID v1 v2\n1 1 3\n"), HasSubstr("X_EGraph.txt: line 3: unknown vertex id '3'"));
  EXPECT_THAT(files.read(good_vertices, "title\nID v1 v2\n1 1 1\n"), HasSubstr("X_EGraph.txt: line 3: self-loop"));
  EXPECT_THAT(files.read(good_vertices, "title\nID v1 v2\n1 1 2\n1 2 1\n"),
              HasSubstr("line 4: duplicate edge id 1 (first on line 3)"));
  EXPECT_THAT(files.read(good_vertices, "title\nID v1 v2\n1 1 2\n2 2 1\n"), HasSubstr("line 4: duplicate link"));
  std::filesystem::remove(files.edges);
  EXPECT_THAT(input_error_message([&] { read_map(files.vertices); }), HasSubstr("X_EGraph.txt: cannot open"));
  EXPECT_THAT(input_error_message([&] { read_map(files.dir / "plain.txt"); }), HasSubstr("no 'VGraph'"));
}

} // namespace
} // namespace hazsim
