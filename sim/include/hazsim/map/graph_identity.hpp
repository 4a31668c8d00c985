#pragma once
//! \file graph_identity.hpp
//! Which map a cache was built for. A planner keeps work per map across missions (searches,
//! adjacency) and must start over on another; the Graph object's address alone does not say so (a
//! new Graph may reuse an old one's address), so the arcs are compared too. Another object with the
//! same content also counts as another map: caches may hold the graph by address.

#include "hazsim/map/graph.hpp"

#include <utility>
#include <vector>

namespace hazsim {

class GraphIdentity {
public:
  //! Whether `graph` is the remembered one: the same object, vertex count and arcs (source,
  //! target, in order). O(|E|).
  bool matches(const Graph& graph) const;
  void remember(const Graph& graph);

private:
  const Graph* graph_ = nullptr;
  std::size_t vertices_ = 0;
  std::vector<std::pair<VertexIndex, VertexIndex>> arcs_;
};

} // namespace hazsim
