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

} // namespace hazsim
