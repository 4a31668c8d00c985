#include "hazsim/map/graph_stats.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <deque>
#include <numeric>
#include <queue>

namespace hazsim {
namespace {

std::size_t find_root(std::vector<std::uint32_t>& parent, std::size_t v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

// Weakly connected components by union–find over the links.
std::vector<std::size_t> component_sizes(const Graph& graph) {
  std::vector<std::uint32_t> parent(graph.vertex_count());
  std::iota(parent.begin(), parent.end(), 0u);
  for (const Link& link : graph.links()) {
    const std::size_t a = find_root(parent, link.source);
    const std::size_t b = find_root(parent, link.target);
    if (a != b) {
      parent[std::max(a, b)] = static_cast<std::uint32_t>(std::min(a, b));
    }
  }
  std::vector<std::size_t> size(graph.vertex_count(), 0);
  for (std::size_t v = 0; v < graph.vertex_count(); ++v) {
    ++size[find_root(parent, v)];
  }
  std::vector<std::size_t> sizes;
  for (std::size_t s : size) {
    if (s > 0) {
      sizes.push_back(s);
    }
  }
  return sizes;
}

// Hop distances from `source` along arcs; returns the farthest reached vertex and its distance.
std::pair<VertexIndex, std::size_t> farthest_in_hops(const Graph& graph, VertexIndex source,
                                                     std::vector<std::uint32_t>& distance) {
  constexpr std::uint32_t unseen = std::numeric_limits<std::uint32_t>::max();
  distance.assign(graph.vertex_count(), unseen);
  std::deque<VertexIndex> frontier{source};
  distance[source] = 0;
  std::pair<VertexIndex, std::size_t> farthest{source, 0};
  while (!frontier.empty()) {
    const VertexIndex v = frontier.front();
    frontier.pop_front();
    if (distance[v] > farthest.second) {
      farthest = {v, distance[v]};
    }
    for (ArcIndex a : graph.out_arcs(v)) {
      const VertexIndex w = graph.arc(a).target;
      if (distance[w] == unseen) {
        distance[w] = distance[v] + 1;
        frontier.push_back(w);
      }
    }
  }
  return farthest;
}

// Length distances from `source` (Dijkstra); returns the farthest reached vertex and its distance.
std::pair<VertexIndex, double> farthest_in_length(const Graph& graph, VertexIndex source, std::vector<double>& distance) {
  distance.assign(graph.vertex_count(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, VertexIndex>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  distance[source] = 0;
  heap.emplace(0.0, source);
  std::pair<VertexIndex, double> farthest{source, 0.0};
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d != distance[v]) {
      continue;
    }
    if (d > farthest.second) {
      farthest = {v, d};
    }
    for (ArcIndex a : graph.out_arcs(v)) {
      const Arc& arc = graph.arc(a);
      if (d + arc.length < distance[arc.target]) {
        distance[arc.target] = d + arc.length;
        heap.emplace(distance[arc.target], arc.target);
      }
    }
  }
  return farthest;
}

// Strongly connected: vertex 0 reaches every vertex and every vertex reaches vertex 0.
bool strongly_connected(const Graph& graph) {
  const auto all = [](const std::vector<bool>& seen) { return std::all_of(seen.begin(), seen.end(), [](bool s) { return s; }); };
  return all(reachable_from(graph, 0)) && all(reaching(graph, 0));
}

} // namespace

GraphStats compute_graph_stats(const Graph& graph) {
  GraphStats stats;
  stats.vertices = graph.vertex_count();
  stats.links = graph.links().size();
  stats.arcs = graph.arc_count();
  stats.directed = graph.directed();
  const std::vector<std::size_t> sizes = component_sizes(graph);
  stats.components = sizes.size();
  stats.largest_component = sizes.empty() ? 0 : *std::max_element(sizes.begin(), sizes.end());
  stats.exits = graph.exits().size();
  stats.min_out_degree = std::numeric_limits<std::size_t>::max();
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    const std::size_t degree = graph.out_arcs(v).size();
    stats.min_out_degree = std::min(stats.min_out_degree, degree);
    stats.max_out_degree = std::max(stats.max_out_degree, degree);
    stats.positioned += graph.vertex(v).has_position ? 1 : 0;
  }
  if (graph.vertex_count() == 0) {
    stats.min_out_degree = 0;
  }
  for (const Vertex& vertex : graph.vertices()) {
    if (vertex.floor) {
      stats.floors.push_back(*vertex.floor);
    }
  }
  std::sort(stats.floors.begin(), stats.floors.end());
  stats.floors.erase(std::unique(stats.floors.begin(), stats.floors.end()), stats.floors.end());
  for (const Link& link : graph.links()) {
    stats.stairs += link.kind == LinkKind::stairs ? 1 : 0;
    stats.elevators += link.kind == LinkKind::elevator ? 1 : 0;
    stats.timed_links += link.time ? 1 : 0;
  }
  stats.strongly_connected = graph.vertex_count() > 0 && stats.components == 1 &&
                             (!graph.directed() || strongly_connected(graph));
  std::vector<std::uint32_t> hops;
  std::vector<double> lengths;
  stats.diameter_exact = graph.vertex_count() <= kExactDiameterLimit;
  if (stats.diameter_exact) {
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      stats.hop_diameter = std::max(stats.hop_diameter, farthest_in_hops(graph, v, hops).second);
      stats.length_diameter = std::max(stats.length_diameter, farthest_in_length(graph, v, lengths).second);
    }
  } else if (graph.vertex_count() > 0) {
    // Double sweep: the farthest vertex from the farthest vertex of vertex 0.
    const VertexIndex far_hops = farthest_in_hops(graph, 0, hops).first;
    stats.hop_diameter = farthest_in_hops(graph, far_hops, hops).second;
    const VertexIndex far_length = farthest_in_length(graph, 0, lengths).first;
    stats.length_diameter = farthest_in_length(graph, far_length, lengths).second;
  }
  return stats;
}

namespace {
std::string exit_ids(const Graph& graph) {
  std::vector<std::string> ids;
  for (VertexIndex e : graph.exits()) {
    ids.push_back(graph.vertex(e).id);
  }
  return ids.empty() ? "none" : fmt::format("{}", fmt::join(ids, ", "));
}
} // namespace

std::string graph_stats_text(const GraphStats& stats, const Graph& graph) {
  const char* bound = stats.diameter_exact ? "" : "≥ ";
  std::string text;
  text += fmt::format("{:<20}{}\n", "vertices", stats.vertices);
  text += fmt::format("{:<20}{} ({} links, {})\n", "arcs", stats.arcs, stats.links,
                      stats.directed ? "directed" : "undirected: two arcs each");
  text += fmt::format("{:<20}{}{}\n", "components", stats.components,
                      stats.components > 1 ? fmt::format(" (largest: {} vertices)", stats.largest_component) : "");
  text += fmt::format("{:<20}{}\n", "strongly connected", stats.strongly_connected ? "yes" : "no");
  text += fmt::format("{:<20}{} – {}\n", stats.directed ? "out-degree" : "degree", stats.min_out_degree,
                      stats.max_out_degree);
  text += fmt::format("{:<20}{}{} arcs, {}{:.2f} length{}\n", "diameter", bound, stats.hop_diameter, bound,
                      stats.length_diameter, stats.components > 1 ? " (within components)" : "");
  text += fmt::format("{:<20}{} of {}\n", "with coordinates", stats.positioned, stats.vertices);
  text += fmt::format("{:<20}{} ({})\n", "exits", stats.exits, exit_ids(graph));
  // Only for maps that have them: every other map's text is unchanged.
  if (!stats.floors.empty()) {
    text += fmt::format("{:<20}{} ({})\n", "floors", stats.floors.size(), fmt::join(stats.floors, ", "));
  }
  if (stats.stairs + stats.elevators + stats.timed_links > 0) {
    text += fmt::format("{:<20}{} walk, {} stairs, {} elevator; {} with a time of their own\n", "link kinds",
                        stats.links - stats.stairs - stats.elevators, stats.stairs, stats.elevators, stats.timed_links);
  }
  return text;
}

std::string graph_stats_json(const GraphStats& stats, const Graph& graph) {
  nlohmann::ordered_json object;
  object["vertices"] = stats.vertices;
  object["links"] = stats.links;
  object["arcs"] = stats.arcs;
  object["directed"] = stats.directed;
  object["components"] = stats.components;
  object["largest_component"] = stats.largest_component;
  object["strongly_connected"] = stats.strongly_connected;
  object["min_degree"] = stats.min_out_degree;
  object["max_degree"] = stats.max_out_degree;
  object["hop_diameter"] = stats.hop_diameter;
  object["length_diameter"] = stats.length_diameter;
  object["diameter_exact"] = stats.diameter_exact;
  object["positioned"] = stats.positioned;
  nlohmann::ordered_json exits = nlohmann::ordered_json::array();
  for (VertexIndex e : graph.exits()) {
    exits.push_back(graph.vertex(e).id);
  }
  object["exits"] = exits;
  object["floors"] = stats.floors;
  object["stairs_links"] = stats.stairs;
  object["elevator_links"] = stats.elevators;
  object["timed_links"] = stats.timed_links;
  return object.dump(2) + "\n";
}

} // namespace hazsim
