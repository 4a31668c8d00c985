#include "hazsim/hazard/ignition_spread.hpp"

#include "hazsim/core/rng.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <stdexcept>

namespace hazsim {
namespace {

// The length of the link joining v and u, an arc either way.
double link_length(const Graph& graph, VertexIndex v, VertexIndex u) {
  std::optional<ArcIndex> arc = graph.find_arc(v, u);
  if (!arc) {
    arc = graph.find_arc(u, v);
  }
  return graph.arc(*arc).length;
}

const SpreadDelayParameters& delay_parameters(const IgnitionSpreadSpec& spec, std::uint32_t a, std::uint32_t b,
                                              double length) {
  if (a == b) {
    return spec.segment[a];
  }
  const double mean_a = spec.segment[a].mean_delay(spec.delay, length);
  const double mean_b = spec.segment[b].mean_delay(spec.delay, length);
  if (mean_a != mean_b) {
    return mean_a > mean_b ? spec.segment[a] : spec.segment[b];
  }
  return spec.segment[std::min(a, b)];
}

double draw_delay(SpreadDelay delay, const SpreadDelayParameters& p, double length, RandomStream stream) {
  switch (delay) {
  case SpreadDelay::exponential: return -std::log1p(-stream.uniform()) / p.rate; // u < 1, so finite
  case SpreadDelay::lognormal: return p.median * std::exp(p.sigma * stream.normal());
  case SpreadDelay::speed: return length / p.speed;
  }
  return 0;
}

std::vector<VertexIndex> draw_ignitions(const IgnitionSpreadSpec& spec, std::span<const VertexIndex> pool,
                                        std::uint64_t seed, std::uint64_t run) {
  if (!spec.ignition_segment) {
    std::vector<VertexIndex> listed = spec.ignitions;
    std::sort(listed.begin(), listed.end());
    return listed;
  }
  // A partial Fisher–Yates shuffle: the first `count` of a uniformly random order of the pool.
  std::vector<VertexIndex> order(pool.begin(), pool.end());
  RandomStream stream(seed, RandomPurpose::hazard_ignition, run);
  const std::size_t count = std::min<std::size_t>(spec.ignition_count, order.size());
  for (std::size_t i = 0; i < count; ++i) {
    std::swap(order[i], order[i + stream.below(order.size() - i)]);
  }
  order.resize(count);
  std::sort(order.begin(), order.end());
  return order;
}

} // namespace

IgnitionSpreadDraws draw_ignition_spread(const HazardSpec& spec, const Graph& graph, const UndirectedAdjacency& adjacency,
                                         std::span<const std::uint32_t> segment_of_vertex,
                                         std::span<const VertexIndex> ignition_pool, std::uint64_t seed,
                                         std::uint64_t run) {
  const IgnitionSpreadSpec& ignition = spec.ignition;
  const std::size_t n = adjacency.vertex_count();
  if (segment_of_vertex.size() != n || graph.vertex_count() != n) {
    throw std::invalid_argument("draw_ignition_spread: one segment per vertex of the map");
  }
  IgnitionSpreadDraws draws;
  draws.ignitions = draw_ignitions(ignition, ignition_pool, seed, run);
  draws.delay.resize(adjacency.slot_count());
  for (VertexIndex v = 0; v < n; ++v) {
    for (std::uint32_t slot = adjacency.first(v); slot < adjacency.first(v + 1); ++slot) {
      const VertexIndex u = adjacency.neighbour(slot);
      // Only a spread speed needs the link's length (to find it, the arcs are searched).
      const double length = ignition.delay == SpreadDelay::speed ? link_length(graph, v, u) : 0;
      const SpreadDelayParameters& p = delay_parameters(ignition, segment_of_vertex[v], segment_of_vertex[u], length);
      draws.delay[slot] = draw_delay(ignition.delay, p, length, RandomStream(seed, RandomPurpose::hazard_delay, run, v, u));
    }
  }
  // Dijkstra over the delays from every ignition at time 0.
  draws.ignition.assign(n, kNeverIgnites);
  using Entry = std::pair<double, VertexIndex>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (const VertexIndex v : draws.ignitions) {
    draws.ignition[v] = 0;
    queue.emplace(0.0, v);
  }
  while (!queue.empty()) {
    const auto [time, v] = queue.top();
    queue.pop();
    if (time > draws.ignition[v]) {
      continue; // reached earlier
    }
    for (std::uint32_t slot = adjacency.first(v); slot < adjacency.first(v + 1); ++slot) {
      const VertexIndex u = adjacency.neighbour(slot);
      const double reached = time + draws.delay[slot];
      if (reached < draws.ignition[u]) {
        draws.ignition[u] = reached;
        queue.emplace(reached, u);
      }
    }
  }
  return draws;
}

std::vector<LevelChange> ignition_spread_changes(const IgnitionSpreadSpec& spec, const IgnitionSpreadDraws& draws,
                                                 std::span<int> levels, double until) {
  std::vector<LevelChange> changes;
  for (VertexIndex v = 0; v < levels.size(); ++v) {
    const double ignited = draws.ignition[v];
    if (ignited > until) {
      continue; // never, or after the last mission could end
    }
    const int start = levels[v];
    int level = start;
    for (const auto& [since, stage] : spec.stages) {
      const double time = ignited + since;
      const int now = std::max(start, stage);
      if (time > until || now == level) {
        continue;
      }
      level = now;
      if (time == 0) {
        levels[v] = now; // burning from the start: its level at time 0
      } else {
        changes.push_back(LevelChange{time, v, now});
      }
    }
  }
  std::sort(changes.begin(), changes.end(), [](const LevelChange& a, const LevelChange& b) {
    return a.time != b.time ? a.time < b.time : a.vertex < b.vertex;
  });
  return changes;
}

} // namespace hazsim
