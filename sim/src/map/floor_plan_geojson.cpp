// Reading a floor plan's GeoJSON (floor_plan.hpp): the features, their kinds and properties. The
// geometry's meaning (walls, overlaps, reachability) is floor_plan_map.cpp's.

#include "hazsim/map/floor_plan.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace hazsim {
namespace {

using json = nlohmann::json;

// The most features and corners a plan may have: far beyond any building, and a bound on the work.
constexpr std::size_t kMostFeatures = 1'000'000;
constexpr std::size_t kMostCorners = 10'000'000;

class PlanReader {
public:
  explicit PlanReader(std::string origin) : origin_(std::move(origin)) {}

  FloorPlan read(const json& document) {
    if (!document.is_object()) {
      fail("", "a plan is a GeoJSON object, not " + std::string(document.type_name()));
    }
    known_keys(document, {"type", "features", "name", "crs", "bbox"}, "", "key");
    if (!document.contains("type") || document["type"] != "FeatureCollection") {
      fail("type", "a plan is a GeoJSON \"FeatureCollection\"");
    }
    if (!document.contains("features") || !document["features"].is_array()) {
      fail("features", "missing or not an array");
    }
    const json& features = document["features"];
    if (features.size() > kMostFeatures) {
      fail("features", fmt::format("{} features; at most {} are supported", features.size(), kMostFeatures));
    }
    for (std::size_t i = 0; i < features.size(); ++i) {
      feature(features[i], fmt::format("features[{}]", i));
    }
    return std::move(plan_);
  }

private:
  [[noreturn]] void fail(const std::string& place, const std::string& problem) const {
    throw InputError(origin_, place, problem);
  }

  void known_keys(const json& object, std::initializer_list<std::string_view> known, const std::string& place,
                  std::string_view what) const {
    for (const auto& [key, value] : object.items()) {
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        fail(place, fmt::format("unknown {} '{}' (known: {})", what, key, fmt::join(known, ", ")));
      }
    }
  }

  std::string text(const json& properties, const char* key, const std::string& place) const {
    if (!properties[key].is_string() || properties[key].get<std::string>().empty()) {
      fail(place, fmt::format("'{}' must be a non-empty string", key));
    }
    return properties[key].get<std::string>();
  }

  std::optional<double> number(const json& properties, const char* key, const std::string& place) const {
    if (!properties.contains(key)) {
      return std::nullopt;
    }
    if (!properties[key].is_number() || !std::isfinite(properties[key].get<double>())) {
      fail(place, fmt::format("'{}' must be a finite number", key));
    }
    return properties[key].get<double>();
  }

  std::optional<int> floor(const json& properties, const std::string& place) const {
    if (!properties.contains("floor")) {
      return std::nullopt;
    }
    if (!properties["floor"].is_number_integer() || std::abs(properties["floor"].get<double>()) > 1000) {
      fail(place, "'floor' must be an integer between -1000 and 1000");
    }
    return properties["floor"].get<int>();
  }

  PlanPoint position(const json& value, const std::string& place) {
    if (!value.is_array() || value.size() != 2 || !value[0].is_number() || !value[1].is_number()) {
      fail(place, "a position is [x, y] (two numbers, metres)");
    }
    const PlanPoint point{value[0].get<double>(), value[1].get<double>()};
    if (!std::isfinite(point.x) || !std::isfinite(point.y) || std::abs(point.x) > kMaxMapCoordinate ||
        std::abs(point.y) > kMaxMapCoordinate) {
      fail(place, fmt::format("a position must be finite and within ±{:g} m", kMaxMapCoordinate));
    }
    if (++corners_ > kMostCorners) {
      fail(place, fmt::format("more than {} positions in the plan", kMostCorners));
    }
    return point;
  }

  std::vector<PlanPoint> positions(const json& value, const std::string& place) {
    if (!value.is_array()) {
      fail(place, "coordinates must be an array of positions");
    }
    std::vector<PlanPoint> points;
    for (std::size_t i = 0; i < value.size(); ++i) {
      points.push_back(position(value[i], place));
    }
    return points;
  }

  static bool has_geometry(const json& feature) {
    return feature.contains("geometry") && !feature["geometry"].is_null();
  }

  // The geometry object of a feature, checked to be of one of `types`.
  const json& geometry(const json& feature, std::initializer_list<std::string_view> types, const std::string& place,
                       std::string_view kind) const {
    if (!has_geometry(feature) || !feature["geometry"].is_object() || !feature["geometry"].contains("type") ||
        !feature["geometry"].contains("coordinates")) {
      fail(place, fmt::format("a {} needs a geometry ({})", kind, fmt::join(types, " or ")));
    }
    const json& g = feature["geometry"];
    const std::string type = g["type"].is_string() ? g["type"].get<std::string>() : "";
    if (std::find(types.begin(), types.end(), type) == types.end()) {
      fail(place, fmt::format("a {}'s geometry is a {}, not {}", kind, fmt::join(types, " or "), g["type"].dump()));
    }
    return g;
  }

  void feature(const json& feature, std::string place) {
    if (!feature.is_object() || feature.value("type", json()) != "Feature") {
      fail(place, "each feature is a GeoJSON object of type \"Feature\"");
    }
    known_keys(feature, {"type", "properties", "geometry", "id", "bbox"}, place, "feature key");
    if (!feature.contains("properties") || !feature["properties"].is_object() ||
        !feature["properties"].contains("kind") || !feature["properties"]["kind"].is_string()) {
      fail(place, "a feature's properties need a \"kind\": \"room\", \"door\", \"exit\", \"stairs\" or \"elevator\"");
    }
    const json& properties = feature["properties"];
    const std::string kind = properties["kind"].get<std::string>();
    if (properties.contains("name") && properties["name"].is_string()) {
      place += fmt::format(" ({} '{}')", kind, properties["name"].get<std::string>());
    }
    if (kind == "room") {
      room(feature, properties, place);
    } else if (kind == "door" || kind == "exit") {
      door(feature, properties, place, kind == "exit");
    } else if (kind == "stairs" || kind == "elevator") {
      connection(feature, properties, place, kind == "stairs" ? LinkKind::stairs : LinkKind::elevator);
    } else {
      fail(place, fmt::format("unknown kind '{}' (known: room, door, exit, stairs, elevator)", kind));
    }
  }

  void room(const json& feature, const json& properties, const std::string& place) {
    known_keys(properties, {"kind", "name", "floor"}, place, "room property");
    if (!properties.contains("name")) {
      fail(place, "a room needs a 'name'");
    }
    PlanRoom room{text(properties, "name", place), floor(properties, place), {}, place};
    if (!names_.insert(room.name).second) {
      fail(place, fmt::format("a second feature named '{}' (room and door names are the map's ids)", room.name));
    }
    const json& coordinates = geometry(feature, {"Polygon"}, place, "room")["coordinates"];
    if (!coordinates.is_array() || coordinates.empty()) {
      fail(place, "a Polygon's coordinates are its rings: [[x, y], …] for the outer wall, then the holes");
    }
    for (std::size_t r = 0; r < coordinates.size(); ++r) {
      room.rings.push_back(positions(coordinates[r], place));
    }
    plan_.rooms.push_back(std::move(room));
  }

  void door(const json& feature, const json& properties, const std::string& place, bool exit) {
    known_keys(properties, {"kind", "name", "floor"}, place, exit ? "exit property" : "door property");
    PlanDoor door;
    door.exit = exit;
    door.place = place;
    door.floor = floor(properties, place);
    if (properties.contains("name")) {
      door.name = text(properties, "name", place);
      if (!names_.insert(door.name).second) {
        fail(place, fmt::format("a second feature named '{}' (room and door names are the map's ids)", door.name));
      }
    }
    const char* kind = exit ? "exit" : "door";
    const json& g = geometry(feature, {"Point", "LineString"}, place, kind);
    if (g["type"] == "Point") {
      door.points.push_back(position(g["coordinates"], place));
    } else {
      door.points = positions(g["coordinates"], place);
      if (door.points.size() != 2) {
        fail(place, fmt::format("a {} drawn as a LineString has two ends, not {} positions", kind, door.points.size()));
      }
    }
    plan_.doors.push_back(std::move(door));
  }

  void connection(const json& feature, const json& properties, const std::string& place, LinkKind kind) {
    known_keys(properties, {"kind", "name", "from", "to", "length", "time"}, place,
               fmt::format("{} property", link_kind_name(kind)));
    if (has_geometry(feature)) {
      fail(place, fmt::format("a {} has no geometry (\"geometry\": null); it joins rooms 'from' and 'to'",
                              link_kind_name(kind)));
    }
    if (!properties.contains("from") || !properties.contains("to")) {
      fail(place, fmt::format("{} need 'from' and 'to' (the names of the two rooms they join)", link_kind_name(kind)));
    }
    PlanConnection connection{text(properties, "from", place), text(properties, "to", place), {}, place};
    connection.traits.kind = kind;
    connection.traits.length = number(properties, "length", place);
    connection.traits.time = number(properties, "time", place);
    if (!connection.traits.length && !connection.traits.time) {
      fail(place, fmt::format("{} need a 'length' (m) or a 'time' (s): floors are not a distance",
                              link_kind_name(kind)));
    }
    plan_.connections.push_back(std::move(connection));
  }

  std::string origin_;
  FloorPlan plan_;
  std::set<std::string> names_;
  std::size_t corners_ = 0;
};

} // namespace

FloorPlan parse_floor_plan(const std::string& text, const std::string& origin) {
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& error) {
    const std::string message = error.what();
    const auto colon = message.find(": ", message.find("parse error"));
    throw InputError(origin, "", "invalid JSON: " + (colon == std::string::npos ? message : message.substr(colon + 2)));
  }
  return PlanReader(origin).read(document);
}

FloorPlan read_floor_plan(const std::filesystem::path& file) { return parse_floor_plan(read_file(file), file.string()); }

} // namespace hazsim
