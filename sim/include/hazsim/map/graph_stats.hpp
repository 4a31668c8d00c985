#pragma once
//! \file graph_stats.hpp
//! What `hazsim map info` reports about a map: size, connectivity, degrees and diameters.

#include "hazsim/map/graph.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace hazsim {

struct GraphStats {
  std::size_t vertices = 0;
  std::size_t links = 0;
  std::size_t arcs = 0;
  bool directed = false;
  std::size_t components = 0;          //!< weakly connected components (links taken both ways)
  std::size_t largest_component = 0;   //!< its number of vertices
  std::size_t min_out_degree = 0, max_out_degree = 0;
  std::size_t exits = 0;
  std::size_t positioned = 0;          //!< vertices with coordinates
  std::vector<int> floors;             //!< the floors vertices are on, increasing (empty: none given)
  std::size_t stairs = 0, elevators = 0; //!< links of those kinds
  std::size_t timed_links = 0;         //!< links with a time of their own
  //! The largest finite distance between two vertices, over pairs where one reaches the other,
  //! in arcs (hops) and in length. Exact by one search from every vertex up to
  //! kExactDiameterLimit vertices; beyond, a double-sweep lower bound (`diameter_exact` false).
  std::size_t hop_diameter = 0;
  double length_diameter = 0;
  bool diameter_exact = true;
  bool strongly_connected = false;     //!< every vertex reaches every other
};

//! Above this many vertices the diameters are lower bounds (all-pairs search is O(V·A)): at 2000
//! vertices the exact search takes well under a second, at 10⁴ (a 100 × 100 grid) about a minute.
inline constexpr std::size_t kExactDiameterLimit = 2000;

GraphStats compute_graph_stats(const Graph& graph);

//! The text `hazsim map info` prints.
std::string graph_stats_text(const GraphStats& stats, const Graph& graph);
//! The same as one JSON object.
std::string graph_stats_json(const GraphStats& stats, const Graph& graph);

} // namespace hazsim
