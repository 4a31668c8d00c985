#include "map_check.hpp"

#include "hazsim/map/graph_stats.hpp"
#include "hazsim/map/map_formats.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hazsim::fuzz {
namespace {

[[noreturn]] void violated(const char* what) {
  std::fprintf(stderr, "map invariant violated: %s\n", what);
  std::abort();
}

void require(bool condition, const char* what) {
  if (!condition) {
    violated(what);
  }
}

void check_invariants(const Graph& graph) {
  require(graph.vertex_count() > 0, "an accepted map has vertices");
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    const Vertex& vertex = graph.vertex(v);
    require(!vertex.id.empty(), "vertex ids are not empty");
    require(graph.find(vertex.id) == v, "ids find their vertex");
    require(!vertex.has_position || (std::isfinite(vertex.x) && std::isfinite(vertex.y)), "coordinates are finite");
    for (ArcIndex a : graph.out_arcs(v)) {
      const Arc& arc = graph.arc(a);
      require(arc.source == v && arc.target < graph.vertex_count() && arc.target != v, "arcs join two vertices");
      require(std::isfinite(arc.length) && arc.length >= 0, "arc lengths are finite and non-negative");
      require(std::isfinite(graph.arc_time(a, 1.0)) && graph.arc_time(a, 1.0) >= 0, "arc times are finite and non-negative");
    }
  }
}

bool same_map(const Graph& a, const Graph& b) {
  if (a.vertex_count() != b.vertex_count() || a.arc_count() != b.arc_count() || a.directed() != b.directed()) {
    return false;
  }
  for (VertexIndex v = 0; v < a.vertex_count(); ++v) {
    const Vertex &x = a.vertex(v), &y = b.vertex(v);
    if (x.id != y.id || x.integer_id != y.integer_id || x.has_position != y.has_position || x.x != y.x ||
        x.y != y.y || x.floor != y.floor || x.room != y.room || x.exit != y.exit) {
      return false;
    }
  }
  for (ArcIndex arc = 0; arc < a.arc_count(); ++arc) {
    if (a.arc(arc).source != b.arc(arc).source || a.arc(arc).target != b.arc(arc).target ||
        a.arc(arc).length != b.arc(arc).length || a.arc_time(arc, 1.0) != b.arc_time(arc, 1.0)) {
      return false;
    }
  }
  return true;
}

} // namespace

void check_accepted_map(const Graph& graph) {
  check_invariants(graph);
  const GraphStats stats = compute_graph_stats(graph);
  require(stats.vertices == graph.vertex_count() && stats.components >= 1, "map statistics are consistent");
  (void)graph_stats_text(stats, graph);
  (void)graph_stats_json(stats, graph);
  // `hazsim map export` must write what reads back as the same map.
  const Graph again = parse_node_link(node_link_json(graph, "fuzz"), "export.json");
  require(same_map(graph, again), "an exported map reads back unchanged");
}

} // namespace hazsim::fuzz
