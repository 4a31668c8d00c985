#include "hazsim/map/map_generators.hpp"

#include "hazsim/core/error.hpp"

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

} // namespace hazsim
