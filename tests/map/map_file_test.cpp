// The binary map file (hazsim-map): lossless round trips with node-link JSON, its checks, the
// choice of a map's form by name or content, `hazsim map convert`, and the streaming JSON reader's
// fast paths (ids that are indices, links in increasing order) against the general ones.

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/map/map_file.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/map_formats.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::TempDir;
using testing::write_text;
using testing::input_error_message;


// Everything a map carries, links as a sorted set (a map's meaning does not depend on link order).
using LinkTuple = std::tuple<std::string, std::string, bool, double, bool, double, LinkKind>;
std::vector<LinkTuple> link_set(const Graph& graph) {
  std::vector<LinkTuple> links;
  for (const Link& link : graph.links()) {
    links.emplace_back(graph.vertex(link.source).id, graph.vertex(link.target).id, link.length.has_value(),
                       link.length.value_or(-1), link.time.has_value(), link.time.value_or(-1), link.kind);
  }
  std::sort(links.begin(), links.end());
  return links;
}

void expect_same_map(const Graph& a, const Graph& b) {
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  EXPECT_EQ(a.directed(), b.directed());
  for (VertexIndex v = 0; v < a.vertex_count(); ++v) {
    const Vertex& x = a.vertex(v);
    const Vertex& y = b.vertex(v);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.integer_id, y.integer_id) << x.id;
    EXPECT_EQ(x.has_position, y.has_position) << x.id;
    EXPECT_EQ(x.x, y.x) << x.id;
    EXPECT_EQ(x.y, y.y) << x.id;
    EXPECT_EQ(x.floor, y.floor) << x.id;
    EXPECT_EQ(x.room, y.room) << x.id;
    EXPECT_EQ(x.exit, y.exit) << x.id;
  }
  EXPECT_EQ(link_set(a), link_set(b));
  ASSERT_EQ(a.arc_count(), b.arc_count());
  for (ArcIndex i = 0; i < a.arc_count(); ++i) {
    EXPECT_EQ(a.arc(i).source, b.arc(i).source);
    EXPECT_EQ(a.arc(i).target, b.arc(i).target);
    EXPECT_EQ(a.arc(i).length, b.arc(i).length);
    EXPECT_EQ(a.arc_time(i, 1.5), b.arc_time(i, 1.5));
  }
}

// Mixed ids, partial positions, floors, rooms, given and derived lengths, links written backwards.
const char* kMixedMap = R"({"directed": false, "multigraph": false, "graph": {},
 "nodes": [{"id": "hall", "x": 0.1, "y": 1e-3, "floor": 1, "room": "H1"}, {"id": 7, "x": 3, "y": 4},
           {"id": "7b"}, {"id": -2, "exit": true, "floor": -1}, {"id": 0.5e1, "x": -1e11, "y": 2}],
 "links": [{"source": 7, "target": "hall"}, {"source": "7b", "target": -2, "length": 2.5},
           {"source": -2, "target": 7, "length": 0}, {"source": "hall", "target": 5.0e0}]})";

TEST(MapFile, RoundTripsEveryAttribute) {
  TempDir dir;
  // Numbers that are not integers are not ids: use an all-valid variant of the map above.
  std::string text = kMixedMap;
  text.replace(text.find("0.5e1"), 5, "\"five\"");
  text.replace(text.find("5.0e0"), 5, "\"five\"");
  const Graph original = parse_node_link(text, "mixed.json");
  write_map_file(original, dir / "m.h5", "mixed");
  const Graph binary = read_map_file(dir / "m.h5");
  expect_same_map(original, binary);
  // JSON → binary → JSON → binary: the same JSON text and the same binary bytes.
  const std::string json_text = node_link_json(binary, "mixed");
  const Graph again = parse_node_link(json_text, "again.json");
  expect_same_map(original, again);
  write_map_file(again, dir / "again.h5", "mixed");
  EXPECT_EQ(read_file(dir / "m.h5"), read_file(dir / "again.h5"));
  EXPECT_EQ(node_link_json(read_map_file(dir / "again.h5"), "mixed"), json_text);
}

TEST(MapFile, RoundTripsDirectedMapsAndGrids) {
  TempDir dir;
  const Graph one_way = parse_node_link(R"({"directed": true, "nodes": [{"id": 1}, {"id": 2, "exit": true}, {"id": 3}],
      "links": [{"source": 2, "target": 1}, {"source": 1, "target": 2}, {"source": 3, "target": 1}]})", "d.json");
  write_map_file(one_way, dir / "d.h5");
  expect_same_map(one_way, read_map_file(dir / "d.h5"));
  const Graph grid = grid_map(GridSpec{7, 9, 2.5});
  write_map(grid, dir / "g.hdf5", "grid");
  expect_same_map(grid, read_map(dir / "g.hdf5"));
}

TEST(MapFile, RoundTripsStairsElevatorsAndTimes) {
  TempDir dir;
  const Graph building = building_map(BuildingSpec{3, 5, 7, 12.5});
  ASSERT_TRUE(building.has_link_times());
  write_map(building, dir / "b.h5", "building");
  expect_same_map(building, read_map(dir / "b.h5"));
  write_map(building, dir / "b.json", "building");
  expect_same_map(building, read_map(dir / "b.json"));
  // A map without kinds or times writes neither dataset (older files keep their bytes).
  write_map(grid_map(GridSpec{2, 2, 1}), dir / "g.h5", "grid");
  const h5::Node root = h5::open_layout(dir / "g.h5", "hazsim-map", 1);
  EXPECT_FALSE(root.has("link_kind"));
  EXPECT_FALSE(root.has("link_time"));
}

TEST(MapFile, FormIsChosenByNameOrContent) {
  TempDir dir;
  const Graph grid = grid_map(GridSpec{3, 4, 1});
  write_map(grid, dir / "g.h5");
  EXPECT_EQ(map_form(dir / "g.h5"), MapForm::map_file);
  fs::copy_file(dir / "g.h5", dir / "g.map");
  EXPECT_EQ(map_form(dir / "g.map"), MapForm::map_file); // by its HDF5 signature
  expect_same_map(grid, read_map(dir / "g.map"));
  write_map(grid, dir / "g.json");
  EXPECT_EQ(map_form(dir / "g.json"), MapForm::node_link);
  write_text(dir / "X_VGraph.txt", "title\nID X Y\n");
  EXPECT_EQ(map_form(dir / "X_VGraph.txt"), MapForm::authors);
}

// A valid file with one dataset or attribute replaced.
template <class T>
fs::path broken_copy(const TempDir& dir, const std::string& dataset, const std::vector<T>& values) {
  const Graph graph = grid_map(GridSpec{2, 3, 1});
  const fs::path file = dir / ("broken_" + dataset + ".h5");
  write_map_file(graph, file);
  {
    const h5::Node root = h5::Node::open_file_rw(file);
    H5Ldelete(root.id(), dataset.c_str(), H5P_DEFAULT);
    root.write<T>(dataset, values);
  }
  return file;
}

TEST(MapFile, RefusesBadFilesNamingTheDataset) {
  TempDir dir;
  const double nan = std::nan("");
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<double>(dir, "x", {0, 1, nan, 0, 1, 2})); }),
              HasSubstr("/x: vertex '2' (entry 2) has a non-finite coordinate"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::uint64_t>(dir, "link_offsets", {0, 2, 1, 3, 4, 5, 7})); }),
              HasSubstr("/link_offsets: not monotone: entry 2 (1) is below entry 1 (2)"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::uint32_t>(dir, "link_targets", {1, 3, 2, 4, 9, 4, 5})); }),
              HasSubstr("/link_targets: entry 4 is vertex 9, out of range (the map has 6)"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::uint32_t>(dir, "link_targets", {1, 3, 2, 4, 2, 4, 5})); }),
              HasSubstr("/link_targets: entry 4 is a self-loop at vertex '2'"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::uint32_t>(dir, "link_targets", {3, 1, 2, 4, 5, 4, 5})); }),
              HasSubstr("not strictly increasing"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::int64_t>(dir, "id", {0, 1, 2, 3, 1, 5})); }),
              HasSubstr("/id: duplicate vertex id '1'"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::uint8_t>(dir, "exit", {0, 2, 0, 0, 0, 0})); }),
              HasSubstr("/exit: entry 1 is 2, not 0 or 1"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<std::uint8_t>(dir, "exit", {0, 1})); }), HasSubstr("/exit: shape"));
  EXPECT_THAT(input_error_message([&] { read_map_file(broken_copy<double>(dir, "link_length", {1, 1, -1, 1, 1, 1, 1})); }),
              HasSubstr("/link_length: entry 2: negative length -1"));
  // An undirected link given both ways is a duplicate.
  const Graph pair = parse_node_link(R"({"directed": true, "nodes": [{"id": 0}, {"id": 1}],
      "links": [{"source": 0, "target": 1}, {"source": 1, "target": 0}]})", "p.json");
  write_map_file(pair, dir / "pair.h5");
  {
    const h5::Node root = h5::Node::open_file_rw(dir / "pair.h5");
    H5Adelete(root.id(), "directed");
    root.set_attribute("directed", std::int64_t{0});
  }
  EXPECT_THAT(input_error_message([&] { read_map_file(dir / "pair.h5"); }), HasSubstr("duplicate link '1' – '0'"));
  write_text(dir / "text.h5", "not a map\n");
  EXPECT_THAT(input_error_message([&] { read_map(dir / "text.h5"); }), HasSubstr("text.h5: not an HDF5 file"));
}

TEST(MapFile, ConvertCommandRoundTrips) {
  TempDir dir;
  write_map(grid_map(GridSpec{4, 5, 1.5}), dir / "g.json", "g");
  const ProcessResult to_binary = testing::run_hazsim({"map", "convert", (dir / "g.json").string(), (dir / "g.h5").string()});
  ASSERT_EQ(to_binary.exit_status, 0) << to_binary.standard_error;
  EXPECT_THAT(to_binary.standard_output, HasSubstr("20 vertices, 31 links, hazsim-map"));
  const ProcessResult back = testing::run_hazsim({"map", "convert", (dir / "g.h5").string(), (dir / "back.json").string()});
  ASSERT_EQ(back.exit_status, 0) << back.standard_error;
  expect_same_map(read_map(dir / "g.json"), read_map(dir / "back.json"));
  const ProcessResult generated = testing::run_hazsim(
      {"map", "generate", "grid", "--rows", "4", "--cols", "5", "--spacing", "1.5", "--out", (dir / "gen.h5").string()});
  ASSERT_EQ(generated.exit_status, 0) << generated.standard_error;
  EXPECT_EQ(map_form(dir / "gen.h5"), MapForm::map_file);
  expect_same_map(read_map(dir / "g.json"), read_map(dir / "gen.h5"));
}

// The builder's fast paths (ids that are indices, links in increasing order) give what its tables
// give: the same errors at the same places, the same graphs.
TEST(MapFile, FastPathsAgreeWithTables) {
  const auto error = [](const std::string& text) { return input_error_message([&] { parse_node_link(text, "m.json"); }); };
  EXPECT_THAT(error(R"({"nodes": [{"id": 0}, {"id": 1}, {"id": 0}], "links": []})"),
              HasSubstr("nodes[2]: duplicate vertex id '0'"));
  EXPECT_THAT(error(R"({"nodes": [{"id": 0}, {"id": 1}, {"id": "01"}], "links": [{"source": "01", "target": 2}]})"),
              HasSubstr("links[0]: unknown vertex id '2'"));
  EXPECT_THAT(error(R"({"nodes": [{"id": 0}, {"id": 1}, {"id": 2}],
      "links": [{"source": 0, "target": 1}, {"source": 1, "target": 2}, {"source": 1, "target": 0}]})"),
              HasSubstr("links[2]: duplicate link '1' – '0'"));
  EXPECT_THAT(error(R"({"nodes": [{"id": 0}, {"id": 1}], "links": [{"source": 0, "target": 1}, {"source": 0, "target": 1}]})"),
              HasSubstr("links[1]: duplicate link"));
  const Graph graph = parse_node_link(R"({"nodes": [{"id": 0}, {"id": 1}, {"id": 2}],
      "links": [{"source": 0, "target": 1}, {"source": 1, "target": 2}]})", "m.json");
  EXPECT_EQ(graph.find("2"), VertexIndex{2});
  EXPECT_FALSE(graph.find("02"));
  EXPECT_FALSE(graph.find("3"));
  EXPECT_FALSE(graph.find("-1"));
}

// The streaming reader finds problems in the order a whole-document check does, whatever order
// the members come in.
TEST(MapFile, StreamingReaderKeepsTheOrderOfErrors) {
  const auto error = [](const std::string& text) { return input_error_message([&] { parse_node_link(text, "m.json"); }); };
  // Links before nodes and "directed" last: still read.
  const Graph late = parse_node_link(R"({"links": [{"source": 1, "target": 2}], "nodes": [{"id": 1}, {"id": 2}],
      "directed": true})", "m.json");
  EXPECT_TRUE(late.directed());
  EXPECT_EQ(late.arc_count(), 1u);
  // A top-level problem after the arrays comes before a node's.
  EXPECT_THAT(error(R"({"nodes": [{"id": 1, "bad": 1}], "links": [], "multigraph": true})"), HasSubstr("multigraph"));
  // A node's problem before a link's, even when the links come first.
  EXPECT_THAT(error(R"({"links": [{"source": 1, "target": 9}], "nodes": [{"id": 1}, {"id": 1}]})"),
              HasSubstr("nodes[1]: duplicate vertex id"));
  // A syntax error anywhere comes first.
  EXPECT_THAT(error(R"({"nodes": [{"id": 1, "bad": 1}], "links": [)"), HasSubstr("invalid JSON"));
  EXPECT_THAT(error(R"({"nodes": [], "links": [], "nodes": []})"), HasSubstr("m.json: nodes: given twice"));
  EXPECT_THAT(error(R"([1, 2])"), HasSubstr("a node-link map is a JSON object, not array"));
}

TEST(MapFile, StreamsAFileLikeItsText) {
  TempDir dir;
  write_text(dir / "bad.json", "{\"nodes\": [{\"id\": 1}],\n \"links\": [NaN]}");
  EXPECT_THAT(input_error_message([&] { read_map(dir / "bad.json"); }),
              HasSubstr("bad.json: line 2, column 12: non-finite number"));
  EXPECT_THAT(input_error_message([&] { read_map(dir / "missing.json"); }), HasSubstr("missing.json: cannot open"));
}

// The JSON writer streams one element at a time, yet writes what nlohmann's dump(1) of the whole
// document writes, byte for byte.
TEST(MapFile, StreamedJsonIsTheWholeDocumentsDump) {
  std::string text = kMixedMap;
  text.replace(text.find("0.5e1"), 5, "\"five\"");
  text.replace(text.find("5.0e0"), 5, "\"five\"");
  for (const Graph& graph : {parse_node_link(text, "m.json"), grid_map(GridSpec{3, 4, 0.1})}) {
    for (const std::string name : {"", "a \"name\""}) {
      const std::string written = node_link_json(graph, name);
      EXPECT_EQ(nlohmann::ordered_json::parse(written).dump(1) + "\n", written);
    }
  }
  const Graph lone = parse_node_link(R"({"nodes": [{"id": 1}], "links": []})", "lone.json");
  EXPECT_EQ(node_link_json(lone), "{\n \"directed\": false,\n \"multigraph\": false,\n \"graph\": {},\n \"nodes\": [\n  {\n"
                                  "   \"id\": 1\n  }\n ],\n \"links\": []\n}\n");
}

} // namespace
} // namespace hazsim
