#include "hazsim/map/graph_identity.hpp"

namespace hazsim {

bool GraphIdentity::matches(const Graph& graph) const {
  if (graph_ != &graph || vertices_ != graph.vertex_count() || arcs_.size() != graph.arc_count()) {
    return false;
  }
  for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
    if (arcs_[a].first != graph.arc(a).source || arcs_[a].second != graph.arc(a).target) {
      return false;
    }
  }
  return true;
}

void GraphIdentity::remember(const Graph& graph) {
  graph_ = &graph;
  vertices_ = graph.vertex_count();
  arcs_.resize(graph.arc_count());
  for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
    arcs_[a] = {graph.arc(a).source, graph.arc(a).target};
  }
}

} // namespace hazsim
