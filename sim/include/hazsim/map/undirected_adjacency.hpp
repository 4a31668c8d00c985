#pragma once
//! \file undirected_adjacency.hpp
//! Which vertices are next to which, whatever the arcs' directions: u and v are neighbours when an
//! arc joins them either way (a loop joins nothing). Each neighbour is listed once, in increasing
//! index; stored compactly (CSR). Used where nearness matters rather than where one may walk:
//! beliefs that spread over the map (planners/spatial_beliefs.hpp) and its fit.

#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class UndirectedAdjacency {
public:
  UndirectedAdjacency() = default;
  explicit UndirectedAdjacency(const Graph& graph);

  std::size_t vertex_count() const { return first_.empty() ? 0 : first_.size() - 1; }
  //! Neighbour slots in all: twice the number of neighbouring pairs.
  std::size_t slot_count() const { return neighbour_.size(); }
  //! The slots of v's neighbours: [first(v), first(v + 1)).
  std::uint32_t first(VertexIndex v) const { return first_[v]; }
  VertexIndex neighbour(std::uint32_t slot) const { return neighbour_[slot]; }
  //! The slot of u in the list of neighbour(slot), where slot is in u's list.
  std::uint32_t reverse(std::uint32_t slot) const { return reverse_[slot]; }
  std::span<const VertexIndex> neighbours(VertexIndex v) const {
    return std::span<const VertexIndex>(neighbour_).subspan(first_[v], first_[v + 1] - first_[v]);
  }

private:
  std::vector<std::uint32_t> first_;
  std::vector<VertexIndex> neighbour_;
  std::vector<std::uint32_t> reverse_;
};

} // namespace hazsim
