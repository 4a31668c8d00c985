#pragma once
//! \file floor_plan.hpp
//! Maps from floor plans (`hazsim map from-plan PLAN.geojson --out MAP.json`).
//!
//! A plan is a GeoJSON FeatureCollection (RFC 7946) in metres, in the plan's own frame (hazsim
//! does not project longitude and latitude). Each feature's `properties.kind` says what it is:
//!   - `"room"`: a Polygon (holes allowed), with a `name` (unique in the plan) and an optional
//!     integer `floor`;
//!   - `"door"`: a Point or a two-point LineString on the wall two rooms of one floor share;
//!   - `"exit"`: a Point or LineString on the wall of exactly one room (an outer wall);
//!   - `"stairs"`, `"elevator"`: no geometry (null), `from` and `to` naming two rooms, and a
//!     `length` (m) or a `time` (s) (an elevator needs the time).
//! Doors and exits take an optional `name`, and a `floor` (required when the plan has rooms on
//! several floors, whose polygons may overlap in the plane).
//!
//! The map: a vertex at every room's centre (its centroid, or a point inside the room when the
//! centroid falls outside it) with the room's name as id and as `room`, and one at every door and
//! exit (the door's midpoint; an exit vertex is an exit). Each door is linked to the centres of its
//! two rooms and each exit to its room's, without a written length, so every length is Euclidean;
//! stairs and elevators link the centres of their rooms with their kind, length and time. The map's
//! links are thus exactly the doors', the exits' and the stairs'. Each room is its vertex's `room`,
//! so a scenario names rooms as segments (`rooms = ["A", …]`).
//!
//! Geometry is Boost.Geometry's: polygon validity (a self-intersecting room is refused), overlap
//! of rooms, and distances from doors to walls. A door lies on a room's wall when both its ends
//! (a point door: the point) are within kDoorTolerance of the room's boundary.

#include "hazsim/map/graph.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! How far (m) a door may lie from a wall and still be on it.
inline constexpr double kDoorTolerance = 0.05;

struct PlanPoint {
  double x = 0, y = 0;
};

struct PlanRoom {
  std::string name;
  std::optional<int> floor;
  std::vector<std::vector<PlanPoint>> rings; //!< the outer ring, then the holes (as written)
  std::string place;                         //!< "features[3] (room 'A')", for messages
};

struct PlanDoor {
  std::string name;                //!< empty: named by its rooms
  bool exit = false;
  std::optional<int> floor;
  std::vector<PlanPoint> points;   //!< one (a point) or two (a segment)
  std::string place;
};

struct PlanConnection {            //!< stairs or an elevator between two rooms
  std::string from, to;
  LinkTraits traits;
  std::string place;
};

struct FloorPlan {
  std::vector<PlanRoom> rooms;
  std::vector<PlanDoor> doors;     //!< doors and exits, in the order written
  std::vector<PlanConnection> connections;
};

//! Parses a plan's GeoJSON text; every problem is an InputError naming `origin` and the feature.
FloorPlan parse_floor_plan(const std::string& text, const std::string& origin);
//! Reads a plan file.
FloorPlan read_floor_plan(const std::filesystem::path& file);

//! The map of a plan; every problem of geometry (an invalid or overlapping room, a door on no
//! wall or on one wall only, a room no exit is reachable from) is an InputError naming `origin`
//! and the feature.
Graph floor_plan_map(const FloorPlan& plan, const std::string& origin);

} // namespace hazsim
