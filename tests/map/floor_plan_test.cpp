// Maps from floor plans (map/floor_plan.hpp): a plan's links are exactly its doors', exits' and
// stairs'; room centres, door midpoints and floors; and every refused plan names its feature.

#include "hazsim/core/error.hpp"
#include "hazsim/map/floor_plan.hpp"

#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <set>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::input_error_message;

std::string room(const std::string& name, double x0, double y0, double x1, double y1, const std::string& extra = "") {
  return fmt::format(R"({{"type": "Feature", "properties": {{"kind": "room", "name": "{}"{}}}, "geometry": {{"type": "Polygon",
    "coordinates": [[[{}, {}], [{}, {}], [{}, {}], [{}, {}], [{}, {}]]]}}}})",
                     name, extra, x0, y0, x1, y0, x1, y1, x0, y1, x0, y0);
}

std::string point(const std::string& kind, double x, double y, const std::string& extra = "") {
  return fmt::format(R"({{"type": "Feature", "properties": {{"kind": "{}"{}}}, "geometry": {{"type": "Point", "coordinates": [{}, {}]}}}})",
                     kind, extra, x, y);
}

std::string segment(const std::string& kind, double x0, double y0, double x1, double y1) {
  return fmt::format(R"({{"type": "Feature", "properties": {{"kind": "{}"}}, "geometry": {{"type": "LineString", "coordinates": [[{}, {}], [{}, {}]]}}}})",
                     kind, x0, y0, x1, y1);
}

std::string plan(const std::vector<std::string>& features) {
  return fmt::format(R"({{"type": "FeatureCollection", "features": [{}]}})", fmt::join(features, ",\n"));
}

Graph map_of(const std::string& text) { return floor_plan_map(parse_floor_plan(text, "plan.geojson"), "plan.geojson"); }

std::string error_of(const std::string& text) {
  return input_error_message([&] { map_of(text); });
}

// Three rooms in a row, a–b–c, 4 m squares; doors a|b and b|c; exits on a's west and c's east wall.
std::vector<std::string> row() {
  return {room("a", 0, 0, 4, 4), room("b", 4, 0, 8, 4), room("c", 8, 0, 12, 4),
          segment("door", 4, 1.5, 4, 2.5), point("door", 8, 2), point("exit", 0, 2), segment("exit", 12, 1, 12, 3)};
}

TEST(FloorPlan, LinksAreExactlyTheDoorsAndExits) {
  const Graph graph = map_of(plan(row()));
  ASSERT_EQ(graph.vertex_count(), 3u + 4u);
  // Every door is linked to the centres of its two rooms, every exit to its room's; nothing else.
  std::set<std::pair<std::string, std::string>> links;
  for (const Link& link : graph.links()) {
    links.emplace(graph.vertex(link.source).id, graph.vertex(link.target).id);
  }
  const std::set<std::pair<std::string, std::string>> expected{{"a", "a|b"}, {"b", "a|b"}, {"b", "b|c"}, {"c", "b|c"},
                                                               {"a", "exit a"}, {"c", "exit c"}};
  EXPECT_EQ(links, expected);
  // Rooms at their centres, doors at their midpoints; lengths Euclidean.
  const Vertex& b = graph.vertex(*graph.find("b"));
  EXPECT_EQ(b.x, 6.0);
  EXPECT_EQ(b.y, 2.0);
  EXPECT_EQ(b.room, "b");
  const Vertex& door = graph.vertex(*graph.find("a|b"));
  EXPECT_EQ(door.x, 4.0);
  EXPECT_EQ(door.y, 2.0);
  EXPECT_TRUE(door.room.empty());
  EXPECT_EQ(graph.exits().size(), 2u);
  EXPECT_TRUE(graph.vertex(*graph.find("exit c")).exit);
  EXPECT_DOUBLE_EQ(graph.arc(*graph.find_arc(*graph.find("a"), *graph.find("a|b"))).length, 2.0);
}

TEST(FloorPlan, AnLShapedRoomsCentreIsInsideIt) {
  const std::string l_room = R"({"type": "Feature", "properties": {"kind": "room", "name": "L"}, "geometry": {"type": "Polygon",
      "coordinates": [[[0, 0], [10, 0], [10, 1], [1, 1], [1, 10], [0, 10]]]}})"; // not closed: closed for it
  const Graph graph = map_of(plan({l_room, point("exit", 5, 0)}));
  const Vertex& centre = graph.vertex(0);
  EXPECT_TRUE((centre.x <= 1 && centre.y <= 10) || (centre.y <= 1 && centre.x <= 10)) << centre.x << ", " << centre.y;
}

TEST(FloorPlan, FloorsAndStairs) {
  const std::string f = R"(, "floor": 1)";
  const Graph graph = map_of(plan({room("hall", 0, 0, 4, 4, R"(, "floor": 0)"), room("upper", 0, 0, 4, 4, f),
                                   point("exit", 0, 2, R"(, "floor": 0)"),
                                   R"({"type": "Feature", "properties": {"kind": "stairs", "from": "hall", "to": "upper",
                                       "length": 7.5}, "geometry": null})"}));
  ASSERT_EQ(graph.vertex_count(), 3u);
  EXPECT_EQ(graph.vertex(*graph.find("upper")).floor, 1);
  const Link& stairs = graph.links().back();
  EXPECT_EQ(stairs.kind, LinkKind::stairs);
  EXPECT_EQ(stairs.length, 7.5);
  // The same rooms on one floor would overlap; a door without its floor is ambiguous.
  EXPECT_THAT(error_of(plan({room("hall", 0, 0, 4, 4), room("upper", 0, 0, 4, 4), point("exit", 0, 2)})),
              HasSubstr("features[1] (room 'upper'): the room overlaps room 'hall' (16 m² in common)"));
  EXPECT_THAT(error_of(plan({room("hall", 0, 0, 4, 4, R"(, "floor": 0)"), room("upper", 0, 0, 4, 4, f),
                             point("exit", 0, 2)})),
              HasSubstr("features[2]: give the door's 'floor': the plan has rooms on several floors"));
}

TEST(FloorPlan, RefusesBadGeometryNamingTheFeature) {
  const std::string bow_tie = R"({"type": "Feature", "properties": {"kind": "room", "name": "bow"}, "geometry": {"type": "Polygon",
      "coordinates": [[[0, 0], [4, 4], [4, 0], [0, 4], [0, 0]]]}})";
  EXPECT_THAT(error_of(plan({bow_tie, point("exit", 0, 2)})),
              HasSubstr("plan.geojson: features[0] (room 'bow'): the room is self-intersecting"));
  std::vector<std::string> nowhere = row();
  nowhere[3] = segment("door", 5, 1, 5, 2);
  EXPECT_THAT(error_of(plan(nowhere)), HasSubstr("features[3]: the door lies on no room's wall (within 0.05 m)"));
  std::vector<std::string> outer = row();
  outer[4] = point("door", 6, 0);
  EXPECT_THAT(error_of(plan(outer)), HasSubstr("features[4]: the door lies on the wall of room 'b' only"));
  std::vector<std::string> between = row();
  between[5] = point("exit", 4, 3);
  EXPECT_THAT(error_of(plan(between)), HasSubstr("features[5]: an exit lies on an outer wall, but this one is on the "
                                                 "walls of rooms 'a', 'b'"));
  std::vector<std::string> corner = row();
  corner[4] = point("door", 4, 4); // on a's, b's walls, and nothing else: fine
  EXPECT_NO_THROW(map_of(plan(corner)));
}

TEST(FloorPlan, EveryRoomMustReachAnExit) {
  std::vector<std::string> closed = row();
  closed.erase(closed.begin() + 4); // no door b|c: c has only its exit, but a and b still reach a's
  EXPECT_NO_THROW(map_of(plan(closed)));
  std::vector<std::string> doorless = row();
  doorless.push_back(room("cupboard", 20, 0, 21, 1));
  EXPECT_THAT(error_of(plan(doorless)), HasSubstr("features[7] (room 'cupboard'): the room has no door"));
  std::vector<std::string> island = row();
  island.push_back(room("x", 20, 0, 24, 4));
  island.push_back(room("y", 24, 0, 28, 4));
  island.push_back(point("door", 24, 2));
  EXPECT_THAT(error_of(plan(island)), HasSubstr("plan.geojson: 2 rooms reach no exit: 'x', 'y'"));
  EXPECT_THAT(error_of(plan({room("a", 0, 0, 4, 4), room("b", 4, 0, 8, 4), point("door", 4, 2)})),
              HasSubstr("the plan has no exit"));
  EXPECT_THAT(error_of(plan({})), HasSubstr("the plan has no room"));
}

TEST(FloorPlan, RefusesMalformedFeatures) {
  EXPECT_THAT(error_of("[]"), HasSubstr("plan.geojson: a plan is a GeoJSON object, not array"));
  EXPECT_THAT(error_of(R"({"type": "Feature"})"), HasSubstr("type: a plan is a GeoJSON \"FeatureCollection\""));
  EXPECT_THAT(error_of(R"({"type": "FeatureCollection", "features": [], "colour": 1})"), HasSubstr("unknown key 'colour'"));
  EXPECT_THAT(error_of(plan({point("window", 0, 0)})), HasSubstr("features[0]: unknown kind 'window'"));
  EXPECT_THAT(error_of(plan({room("a", 0, 0, 4, 4, R"(, "colour": "red")")})),
              HasSubstr("features[0] (room 'a'): unknown room property 'colour'"));
  EXPECT_THAT(error_of(plan({room("a", 0, 0, 4, 4), room("a", 4, 0, 8, 4)})), HasSubstr("a second feature named 'a'"));
  EXPECT_THAT(error_of(plan({point("room", 0, 0, R"(, "name": "p")")})),
              HasSubstr("a room's geometry is a Polygon, not \"Point\""));
  EXPECT_THAT(error_of(plan({R"({"type": "Feature", "properties": {"kind": "door"}, "geometry": {"type": "LineString",
                                "coordinates": [[0, 0], [1, 0], [2, 0]]}})"})),
              HasSubstr("a door drawn as a LineString has two ends, not 3 positions"));
  EXPECT_THAT(error_of(plan({R"({"type": "Feature", "properties": {"kind": "stairs", "from": "a", "to": "b"}, "geometry": null})"})),
              HasSubstr("stairs need a 'length' (m) or a 'time' (s)"));
  EXPECT_THAT(error_of(plan({point("door", 0, 1e300)})), HasSubstr("a position must be finite and within"));
  EXPECT_THAT(error_of(R"({"type": "FeatureCollection", "features": [)"), HasSubstr("plan.geojson: invalid JSON"));
  std::vector<std::string> stairs = row();
  stairs.push_back(R"({"type": "Feature", "properties": {"kind": "elevator", "from": "a", "to": "zz", "time": 5}, "geometry": null})");
  EXPECT_THAT(error_of(plan(stairs)), HasSubstr("features[7]: unknown vertex id 'zz'"));
}

} // namespace
} // namespace hazsim
