#pragma once
//! \file map_generators.hpp
//! Maps made by a rule rather than drawn by hand, for scaling studies (`hazsim map generate`).
//!
//! The grid: R rows × C columns of vertices `spacing` metres apart, each linked to its four
//! neighbours (undirected links without a written length, so every arc's length is the Euclidean
//! distance of its ends: `spacing`). Vertex r·C + c (ids are integers, row-major from 0) lies at
//! x = c·spacing, y = r·spacing. The exits are four doors, one in the middle of each outer wall:
//! row 0 and row R − 1 at column ⌊C/2⌋, column 0 and column C − 1 at row ⌊R/2⌋ (fewer than four
//! when a grid is one row or column wide and doors coincide). A team starting at the centre
//! vertex ⌊R/2⌋·C + ⌊C/2⌋ is then about min(R, C)/2 arcs from the nearest door.

#include "hazsim/map/graph.hpp"

#include <cstdint>

namespace hazsim {

//! The largest grid `grid_map` makes: 10⁷ vertices (about 1 GB of node-link JSON).
inline constexpr std::uint64_t kMaxGridVertices = 10'000'000;

struct GridSpec {
  std::uint32_t rows = 0;
  std::uint32_t columns = 0;
  double spacing = 1.0; //!< metres between neighbours
};

//! The grid map; UsageError unless rows, columns ≥ 1, rows·columns ≤ kMaxGridVertices and the
//! spacing is positive with every coordinate within kMaxMapCoordinate.
Graph grid_map(const GridSpec& spec);

//! The index (= integer id) of the grid's centre vertex, ⌊R/2⌋·C + ⌊C/2⌋.
VertexIndex grid_centre(const GridSpec& spec);

//! The building: F floors, numbered 0 (the ground floor) to F − 1, each a straight corridor with
//! R rooms off it, joined by two stairwells, one at each end of the corridor.
//!
//! On every floor the corridor has K = ⌈R/2⌉ + 2 vertices 4 m apart along x (y = 0): the first
//! and the last are the stairwells' landings, the others each serve two rooms. Room i opens onto
//! corridor vertex 1 + ⌊i/2⌋, on the north side (y > 0) when i is even, else the south; its vertex
//! is its centre, at a depth of 3 to 7 m from the corridor, drawn per room from the seed. Two rooms
//! side by side on the same side of the corridor share a connecting door with probability 1/4
//! (drawn likewise). Each landing is linked to the same landing one floor up by a flight of
//! stairs, a link of kind "stairs" 8 m long (two half-flights of a 3.5 m storey). The exits are the
//! two ground-floor landings (the stairwells' doors out) and a main entrance in the middle of the
//! ground floor's south side, 9 m from the corridor (beyond the deepest room). With an elevator time T > 0, every floor also
//! has an elevator lobby in the corridor's middle (y = −2 m), and each lobby is linked to the one
//! above by a link of kind "elevator" taking T seconds. Every vertex has its floor and its room
//! ("F2 corridor", "F2 stairs west", "F2 room 5", "F0 entrance", …). Ids are integers, floor by
//! floor: the corridor (west to east), then the rooms (in order i), then the lobby; the entrance last.
struct BuildingSpec {
  std::uint32_t floors = 0;
  std::uint32_t rooms = 0;    //!< per floor
  std::uint64_t seed = 0;
  double elevator_time = 0;   //!< seconds per floor-to-floor ride; 0: no elevator
};

//! The most floors and rooms per floor `building_map` makes.
inline constexpr std::uint32_t kMaxBuildingFloors = 200;
inline constexpr std::uint32_t kMaxBuildingRooms = 10'000;

//! The building map; UsageError unless 1 ≤ floors ≤ kMaxBuildingFloors, 1 ≤ rooms ≤
//! kMaxBuildingRooms and the elevator time is finite and ≥ 0.
Graph building_map(const BuildingSpec& spec);

//! The vertex index of room i (0-based) on a floor of the building.
VertexIndex building_room(const BuildingSpec& spec, std::uint32_t floor, std::uint32_t room);

} // namespace hazsim
