// The map of a floor plan (floor_plan.hpp): rooms checked and placed with Boost.Geometry, doors
// found on the walls they lie on, and every room required to reach an exit.

#include "hazsim/map/floor_plan.hpp"

#include "hazsim/core/error.hpp"

// Boost 1.74's geometry includes a header Boost.Math has deprecated; the warning is not ours.
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/algorithms/point_on_surface.hpp> // not in boost/geometry.hpp
#include <boost/geometry/geometries/linestring.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>

namespace hazsim {
namespace {

namespace bg = boost::geometry;
using Point = bg::model::d2::point_xy<double>;
using Polygon = bg::model::polygon<Point>; // clockwise, closed: bg::correct turns any ring so
using Walls = bg::model::multi_linestring<bg::model::linestring<Point>>;
using Box = bg::model::box<Point>;

// Why Boost.Geometry finds a polygon invalid, in a plan's words.
std::string invalid_reason(bg::validity_failure_type failure) {
  switch (failure) {
  case bg::failure_few_points: return "has fewer than three distinct corners";
  case bg::failure_wrong_topological_dimension: return "has no area (its corners are on one line)";
  case bg::failure_spikes: return "has a spike (an edge that doubles back on itself)";
  case bg::failure_self_intersections:
  // After bg::correct a ring is turned the right way unless its signed area is not a number it
  // can use: a ring whose walls cross (a bow tie's halves cancel).
  case bg::failure_wrong_orientation: return "is self-intersecting (two of its walls cross)";
  case bg::failure_interior_rings_outside: return "has a hole outside its outer wall";
  case bg::failure_nested_interior_rings: return "has a hole inside another hole";
  case bg::failure_disconnected_interior: return "has holes that cut it in pieces";
  case bg::failure_intersecting_interiors: return "has holes that overlap";
  case bg::failure_invalid_coordinate: return "has a corner that is not a finite number";
  default: return "is not a valid polygon";
  }
}

struct Room {
  const PlanRoom* plan = nullptr;
  Polygon polygon;
  Walls walls; // every ring, as lines
  Box box;
};

Room checked_room(const PlanRoom& plan, const std::string& origin) {
  Room room;
  room.plan = &plan;
  for (std::size_t r = 0; r < plan.rings.size(); ++r) {
    auto& ring = r == 0 ? room.polygon.outer() : room.polygon.inners().emplace_back();
    for (const PlanPoint& p : plan.rings[r]) {
      ring.emplace_back(p.x, p.y);
    }
  }
  bg::correct(room.polygon); // orientation and closure, whichever way the plan drew the rings
  bg::validity_failure_type failure = bg::no_failure;
  if (!bg::is_valid(room.polygon, failure)) {
    throw InputError(origin, plan.place, "the room " + invalid_reason(failure));
  }
  if (!(bg::area(room.polygon) > 0)) {
    throw InputError(origin, plan.place, "the room has no area");
  }
  const auto add_ring = [&](const auto& ring) { room.walls.emplace_back(ring.begin(), ring.end()); };
  add_ring(room.polygon.outer());
  for (const auto& inner : room.polygon.inners()) {
    add_ring(inner);
  }
  bg::envelope(room.polygon, room.box);
  return room;
}

// Two rooms of one floor may share walls but not floor area.
void require_no_overlap(const std::vector<Room>& rooms, const std::string& origin) {
  std::vector<std::size_t> order(rooms.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Sweep along x: only rooms whose boxes overlap in x are compared.
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return rooms[a].box.min_corner().x() < rooms[b].box.min_corner().x(); });
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Room& a = rooms[order[i]];
    for (std::size_t j = i + 1; j < order.size(); ++j) {
      const Room& b = rooms[order[j]];
      if (b.box.min_corner().x() >= a.box.max_corner().x()) {
        break;
      }
      if (a.plan->floor != b.plan->floor || !bg::intersects(a.box, b.box)) {
        continue;
      }
      std::vector<Polygon> shared;
      bg::intersection(a.polygon, b.polygon, shared);
      double area = 0;
      for (const Polygon& piece : shared) {
        area += bg::area(piece);
      }
      if (area > kDoorTolerance * kDoorTolerance) {
        const Room& later = order[i] > order[j] ? a : b;
        const Room& earlier = order[i] > order[j] ? b : a;
        throw InputError(origin, later.plan->place,
                         fmt::format("the room overlaps room '{}' ({:.3g} m² in common)", earlier.plan->name, area));
      }
    }
  }
}

// The room's centre: its centroid when that lies inside it, else a point inside (an L-shaped
// room's centroid may fall in the corner it lacks).
Point centre_of(const Room& room) {
  Point centre;
  bg::centroid(room.polygon, centre);
  if (!bg::within(centre, room.polygon)) {
    bg::point_on_surface(room.polygon, centre);
  }
  return centre;
}

// The rooms whose walls a door lies on: both its ends (or its point) within kDoorTolerance of
// their boundary, on the door's floor.
std::vector<const Room*> rooms_of_door(const PlanDoor& door, const std::vector<Room>& rooms) {
  std::vector<const Room*> found;
  for (const Room& room : rooms) {
    if (door.floor && door.floor != room.plan->floor) {
      continue;
    }
    Box near = room.box;
    near.min_corner().x(near.min_corner().x() - kDoorTolerance);
    near.min_corner().y(near.min_corner().y() - kDoorTolerance);
    near.max_corner().x(near.max_corner().x() + kDoorTolerance);
    near.max_corner().y(near.max_corner().y() + kDoorTolerance);
    const bool on_wall = std::all_of(door.points.begin(), door.points.end(), [&](const PlanPoint& p) {
      const Point point(p.x, p.y);
      return bg::within(point, near) && bg::distance(point, room.walls) <= kDoorTolerance;
    });
    if (on_wall) {
      found.push_back(&room);
    }
  }
  return found;
}

std::string room_names(const std::vector<const Room*>& rooms) {
  std::vector<std::string> names;
  for (const Room* room : rooms) {
    names.push_back("'" + room->plan->name + "'");
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

// The distinct floors the rooms are on (none when no room gives one).
std::set<int> floors_of(const FloorPlan& plan) {
  std::set<int> floors;
  for (const PlanRoom& room : plan.rooms) {
    if (room.floor) {
      floors.insert(*room.floor);
    }
  }
  return floors;
}

// The door's rooms, checked: a door joins two rooms, an exit lies on one room's wall.
std::vector<const Room*> checked_rooms_of_door(const PlanDoor& door, const std::vector<Room>& rooms,
                                               const std::string& origin) {
  const std::vector<const Room*> found = rooms_of_door(door, rooms);
  const char* what = door.exit ? "exit" : "door";
  if (found.empty()) {
    throw InputError(origin, door.place,
                     fmt::format("the {} lies on no room's wall (within {:g} m)", what, kDoorTolerance));
  }
  if (door.exit && found.size() > 1) {
    throw InputError(origin, door.place,
                     fmt::format("an exit lies on an outer wall, but this one is on the walls of rooms {}",
                                 room_names(found)));
  }
  if (!door.exit && found.size() == 1) {
    throw InputError(origin, door.place,
                     fmt::format("the door lies on the wall of room {} only (a door joins two rooms; a way out is "
                                 "of kind \"exit\")", room_names(found)));
  }
  if (!door.exit && found.size() > 2) {
    throw InputError(origin, door.place,
                     fmt::format("the door lies on the walls of rooms {} (a door joins two rooms)", room_names(found)));
  }
  return found;
}

// "A|B", "exit A": a door's id when the plan names none, numbered when that pair has several.
std::string door_id(const PlanDoor& door, const std::vector<const Room*>& rooms, std::map<std::string, int>& uses) {
  if (!door.name.empty()) {
    return door.name;
  }
  const std::string base =
      door.exit ? "exit " + rooms[0]->plan->name : rooms[0]->plan->name + "|" + rooms[1]->plan->name;
  const int use = ++uses[base];
  return use == 1 ? base : fmt::format("{} {}", base, use);
}

// Every room must reach an exit: a room without a door is named as such, else those cut off.
void require_every_room_reaches_an_exit(const Graph& graph, std::size_t room_count, const std::string& origin,
                                        const FloorPlan& plan) {
  std::vector<bool> reaches(graph.vertex_count(), false);
  for (VertexIndex exit : graph.exits()) {
    const std::vector<bool> from_exit = reaching(graph, exit);
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      reaches[v] = reaches[v] || from_exit[v];
    }
  }
  std::vector<std::string> cut_off;
  for (VertexIndex r = 0; r < room_count; ++r) {
    if (graph.out_arcs(r).empty()) {
      throw InputError(origin, plan.rooms[r].place, "the room has no door");
    }
    if (!reaches[r]) {
      cut_off.push_back("'" + plan.rooms[r].name + "'");
    }
  }
  if (!cut_off.empty()) {
    const std::size_t shown = std::min<std::size_t>(cut_off.size(), 5);
    throw InputError(origin, "",
                     fmt::format("{} room{} reach{} no exit: {}{}", cut_off.size(), cut_off.size() == 1 ? "" : "s",
                                 cut_off.size() == 1 ? "es" : "", fmt::join(cut_off.begin(), cut_off.begin() + shown, ", "),
                                 cut_off.size() > shown ? ", …" : ""));
  }
}

Graph map_of_plan(const FloorPlan& plan, const std::string& origin) {
  if (plan.rooms.empty()) {
    throw InputError(origin, "features", "the plan has no room (a feature of kind \"room\")");
  }
  std::vector<Room> rooms;
  rooms.reserve(plan.rooms.size());
  for (const PlanRoom& room : plan.rooms) {
    rooms.push_back(checked_room(room, origin));
  }
  require_no_overlap(rooms, origin);
  const bool several_floors = floors_of(plan).size() > 1;

  GraphBuilder builder(origin, /*directed=*/false);
  for (const Room& room : rooms) {
    const Point centre = centre_of(room);
    Vertex vertex;
    vertex.id = room.plan->name;
    vertex.has_position = true;
    vertex.x = centre.x();
    vertex.y = centre.y();
    vertex.floor = room.plan->floor;
    vertex.room = room.plan->name;
    builder.add_vertex(std::move(vertex), room.plan->place);
  }
  std::map<std::string, int> uses;
  bool any_exit = false;
  for (const PlanDoor& door : plan.doors) {
    if (several_floors && !door.floor) {
      throw InputError(origin, door.place, "give the door's 'floor': the plan has rooms on several floors");
    }
    const std::vector<const Room*> found = checked_rooms_of_door(door, rooms, origin);
    Vertex vertex;
    vertex.id = door_id(door, found, uses);
    vertex.has_position = true;
    vertex.x = (door.points.front().x + door.points.back().x) / 2;
    vertex.y = (door.points.front().y + door.points.back().y) / 2;
    vertex.floor = found[0]->plan->floor;
    vertex.exit = door.exit;
    any_exit = any_exit || door.exit;
    builder.add_vertex(vertex, door.place);
    for (const Room* room : found) {
      builder.add_link(room->plan->name, vertex.id, std::nullopt, door.place);
    }
  }
  for (const PlanConnection& connection : plan.connections) {
    builder.add_link(connection.from, connection.to, connection.traits, connection.place);
  }
  if (!any_exit) {
    throw InputError(origin, "features", "the plan has no exit (a feature of kind \"exit\" on an outer wall)");
  }
  Graph graph = std::move(builder).build();
  require_every_room_reaches_an_exit(graph, plan.rooms.size(), origin, plan);
  return graph;
}

} // namespace

Graph floor_plan_map(const FloorPlan& plan, const std::string& origin) {
  try {
    return map_of_plan(plan, origin);
  } catch (const bg::exception& error) {
    // Boost.Geometry refuses geometry it cannot compute robustly (rooms checked valid may still
    // be degenerate at extreme coordinates): the plan is the problem, so it is reported as such.
    throw InputError(origin, "", fmt::format("the plan's geometry cannot be computed ({})", error.what()));
  }
}

} // namespace hazsim
