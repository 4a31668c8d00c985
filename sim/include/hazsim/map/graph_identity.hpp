#pragma once
//! \file graph_identity.hpp
//! Which map a cache was built for. A planner keeps work per map across missions (searches,
//! adjacency) and must start over on another; the Graph object's address alone does not say so (a
//! new Graph may reuse an old one's address), so its serial (graph.hpp: GraphSerial) is compared
//! too, in O(1) at every mission start. Another object with the same content also counts as
//! another map: caches may hold the graph by address.

#include "hazsim/map/graph.hpp"

#include <cstdint>

namespace hazsim {

class GraphIdentity {
public:
  //! Whether `graph` is the remembered one: the same object, with the same serial.
  bool matches(const Graph& graph) const { return graph_ == &graph && serial_ == graph.serial(); }
  void remember(const Graph& graph) {
    graph_ = &graph;
    serial_ = graph.serial();
  }

private:
  const Graph* graph_ = nullptr;
  std::uint64_t serial_ = 0; // serials start at 1
};

} // namespace hazsim
