#include "hazsim/map/undirected_adjacency.hpp"

#include <algorithm>

namespace hazsim {

UndirectedAdjacency::UndirectedAdjacency(const Graph& graph) {
  const std::size_t n = graph.vertex_count();
  std::vector<std::vector<VertexIndex>> lists(n);
  for (VertexIndex u = 0; u < n; ++u) {
    for (ArcIndex a : graph.out_arcs(u)) {
      const VertexIndex v = graph.arc(a).target;
      if (v != u) {
        lists[u].push_back(v);
        lists[v].push_back(u);
      }
    }
  }
  first_.assign(1, 0);
  for (auto& list : lists) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    neighbour_.insert(neighbour_.end(), list.begin(), list.end());
    first_.push_back(static_cast<std::uint32_t>(neighbour_.size()));
  }
  reverse_.resize(neighbour_.size());
  for (VertexIndex u = 0; u < n; ++u) {
    for (std::uint32_t slot = first_[u]; slot < first_[u + 1]; ++slot) {
      const VertexIndex v = neighbour_[slot];
      const auto begin = neighbour_.begin() + first_[v], end = neighbour_.begin() + first_[v + 1];
      reverse_[slot] = static_cast<std::uint32_t>(std::lower_bound(begin, end, u) - neighbour_.begin());
    }
  }
}

} // namespace hazsim
