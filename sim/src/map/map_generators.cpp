#include "hazsim/map/map_generators.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/rng.hpp"

#include <fmt/format.h>

#include <cmath>

namespace hazsim {

namespace {

void check(const GridSpec& spec) {
  if (spec.rows < 1 || spec.columns < 1) {
    throw UsageError(fmt::format("a grid needs at least one row and one column, not {} × {}", spec.rows, spec.columns));
  }
  const std::uint64_t vertices = std::uint64_t{spec.rows} * spec.columns;
  if (vertices > kMaxGridVertices) {
    throw UsageError(fmt::format("a {} × {} grid has {} vertices; at most {} are supported", spec.rows, spec.columns,
                                 vertices, kMaxGridVertices));
  }
  const double extent = std::max(spec.rows, spec.columns) * spec.spacing;
  if (!(spec.spacing > 0) || !std::isfinite(spec.spacing) || !(extent <= kMaxMapCoordinate)) {
    throw UsageError(fmt::format("the spacing must be positive and keep every coordinate within {:g} m",
                                 kMaxMapCoordinate));
  }
}

} // namespace

VertexIndex grid_centre(const GridSpec& spec) { return spec.rows / 2 * spec.columns + spec.columns / 2; }

Graph grid_map(const GridSpec& spec) {
  check(spec);
  const std::uint32_t rows = spec.rows;
  const std::uint32_t columns = spec.columns;
  const auto index = [columns](std::uint32_t r, std::uint32_t c) { return static_cast<VertexIndex>(r * columns + c); };
  std::vector<Vertex> vertices(std::size_t{rows} * columns);
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < columns; ++c) {
      Vertex& vertex = vertices[index(r, c)];
      vertex.id = std::to_string(index(r, c));
      vertex.integer_id = true;
      vertex.has_position = true;
      vertex.x = c * spec.spacing;
      vertex.y = r * spec.spacing;
    }
  }
  for (const VertexIndex door : {index(0, columns / 2), index(rows - 1, columns / 2), index(rows / 2, 0),
                                 index(rows / 2, columns - 1)}) {
    vertices[door].exit = true;
  }
  std::vector<Link> links;
  links.reserve(2 * vertices.size());
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < columns; ++c) {
      if (c + 1 < columns) {
        links.push_back(Link{index(r, c), index(r, c + 1), std::nullopt});
      }
      if (r + 1 < rows) {
        links.push_back(Link{index(r, c), index(r + 1, c), std::nullopt});
      }
    }
  }
  // Valid by construction (distinct ids, no loops or duplicate links), so no GraphBuilder checks.
  return Graph(std::move(vertices), std::move(links), /*directed=*/false);
}

namespace {

constexpr double kCorridorSpacing = 4.0; // metres between corridor vertices
constexpr double kStairsLength = 8.0;    // metres walked per storey
constexpr double kEntranceDepth = 9.0;   // metres from the corridor to the main entrance, beyond the rooms
constexpr double kLobbyOffset = -2.0;    // the elevator lobby's y

std::uint32_t corridor_length(const BuildingSpec& spec) { return (spec.rooms + 1) / 2 + 2; }

std::uint32_t floor_size(const BuildingSpec& spec) {
  return corridor_length(spec) + spec.rooms + (spec.elevator_time > 0 ? 1 : 0);
}

void check(const BuildingSpec& spec) {
  if (spec.floors < 1 || spec.floors > kMaxBuildingFloors) {
    throw UsageError(fmt::format("a building has 1 to {} floors, not {}", kMaxBuildingFloors, spec.floors));
  }
  if (spec.rooms < 1 || spec.rooms > kMaxBuildingRooms) {
    throw UsageError(fmt::format("a floor has 1 to {} rooms, not {}", kMaxBuildingRooms, spec.rooms));
  }
  if (!std::isfinite(spec.elevator_time) || spec.elevator_time < 0 || spec.elevator_time > kMaxLinkTime) {
    throw UsageError(fmt::format("the elevator time must be between 0 (no elevator) and {:g} s", kMaxLinkTime));
  }
}

} // namespace

VertexIndex building_room(const BuildingSpec& spec, std::uint32_t floor, std::uint32_t room) {
  return floor * floor_size(spec) + corridor_length(spec) + room;
}

Graph building_map(const BuildingSpec& spec) {
  check(spec);
  const std::uint32_t corridor = corridor_length(spec);
  const std::uint32_t middle = corridor / 2; // the elevator lobby's and the entrance's corridor vertex
  const bool elevator = spec.elevator_time > 0;
  std::vector<Vertex> vertices;
  std::vector<Link> links;
  const auto add = [&](double x, double y, std::uint32_t floor, std::string room) {
    Vertex vertex;
    vertex.id = std::to_string(vertices.size());
    vertex.integer_id = true;
    vertex.has_position = true;
    vertex.x = x;
    vertex.y = y;
    vertex.floor = static_cast<int>(floor);
    vertex.room = std::move(room);
    vertices.push_back(std::move(vertex));
    return static_cast<VertexIndex>(vertices.size() - 1);
  };
  const auto link = [&](VertexIndex a, VertexIndex b, LinkKind kind = LinkKind::walk) {
    Link l{a, b};
    l.kind = kind;
    if (kind == LinkKind::stairs) {
      l.length = kStairsLength;
    } else if (kind == LinkKind::elevator) {
      l.time = spec.elevator_time;
    }
    links.push_back(l);
  };
  for (std::uint32_t f = 0; f < spec.floors; ++f) {
    const std::string floor_name = fmt::format("F{}", f);
    const VertexIndex first = add(0, 0, f, floor_name + " stairs west");
    for (std::uint32_t k = 1; k + 1 < corridor; ++k) {
      add(k * kCorridorSpacing, 0, f, floor_name + " corridor");
      link(first + k - 1, first + k);
    }
    add((corridor - 1) * kCorridorSpacing, 0, f, floor_name + " stairs east");
    link(first + corridor - 2, first + corridor - 1);
    for (std::uint32_t i = 0; i < spec.rooms; ++i) {
      RandomStream draws(spec.seed, RandomPurpose::map_generator, f, i);
      const double depth = 3.0 + 4.0 * draws.uniform();
      const std::uint32_t door = 1 + i / 2;
      const VertexIndex room = add(door * kCorridorSpacing, i % 2 == 0 ? depth : -depth, f,
                                   fmt::format("{} room {}", floor_name, i));
      link(first + door, room);
      // A connecting door to the room two before (the neighbour on the same side).
      if (i >= 2 && draws.uniform() < 0.25) {
        link(room - 2, room);
      }
    }
    if (elevator) {
      const VertexIndex lobby = add(middle * kCorridorSpacing, kLobbyOffset, f, floor_name + " elevator");
      link(first + middle, lobby);
      if (f > 0) {
        link(lobby - floor_size(spec), lobby, LinkKind::elevator);
      }
    }
    if (f > 0) {
      const VertexIndex below = first - floor_size(spec);
      link(below, first, LinkKind::stairs);
      link(below + corridor - 1, first + corridor - 1, LinkKind::stairs);
    }
  }
  vertices[0].exit = true;
  vertices[corridor - 1].exit = true;
  const VertexIndex entrance = add(middle * kCorridorSpacing, -kEntranceDepth, 0, "F0 entrance");
  vertices[entrance].exit = true;
  link(middle, entrance);
  // Valid by construction (distinct ids, no loops or duplicate links), so no GraphBuilder checks.
  return Graph(std::move(vertices), std::move(links), /*directed=*/false);
}

} // namespace hazsim
