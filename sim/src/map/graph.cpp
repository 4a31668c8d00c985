#include "hazsim/map/graph.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <deque>

namespace hazsim {

namespace {

// True when `id` is the decimal text of `index` (no sign, no leading zero).
bool id_is_index(std::string_view id, std::size_t index) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(id.data(), id.data() + id.size(), value);
  return error == std::errc() && end == id.data() + id.size() && value == index && (id.size() == 1 || id[0] != '0');
}

// The index an id names when every id is its index, if it is in range.
std::optional<VertexIndex> index_of_index_id(std::string_view id, std::size_t count) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(id.data(), id.data() + id.size(), value);
  if (error != std::errc() || end != id.data() + id.size() || value >= count || !id_is_index(id, value)) {
    return std::nullopt;
  }
  return static_cast<VertexIndex>(value);
}

} // namespace

std::uint64_t GraphSerial::next() {
  static std::atomic<std::uint64_t> counter{0};
  return counter.fetch_add(1, std::memory_order_relaxed) + 1;
}

std::string_view link_kind_name(LinkKind kind) {
  switch (kind) {
  case LinkKind::walk: return "walk";
  case LinkKind::stairs: return "stairs";
  case LinkKind::elevator: return "elevator";
  }
  return "walk";
}

std::optional<LinkKind> link_kind_named(std::string_view name) {
  for (LinkKind kind : {LinkKind::walk, LinkKind::stairs, LinkKind::elevator}) {
    if (name == link_kind_name(kind)) {
      return kind;
    }
  }
  return std::nullopt;
}

namespace {
// A given length or time: finite, ≥ 0, at most `most` (in `unit`).
std::string measure_problem(double value, std::string_view what, double most, std::string_view unit) {
  if (!std::isfinite(value)) {
    return fmt::format("{} is not finite", what);
  }
  if (value < 0) {
    return fmt::format("negative {} {:g}", what, value);
  }
  if (value > most) {
    return fmt::format("{} {:g} is above {:g} {}", what, value, most, unit);
  }
  return {};
}
} // namespace

std::string link_length_problem(double length) { return measure_problem(length, "length", kMaxLinkLength, "m"); }

std::string link_time_problem(double time) { return measure_problem(time, "time", kMaxLinkTime, "s"); }

Graph::Graph(std::vector<Vertex> vertices, std::vector<Link> links, bool directed)
    : vertices_(std::move(vertices)), links_(std::move(links)), directed_(directed) {
  for (VertexIndex v = 0; v < vertices_.size() && ids_are_indices_; ++v) {
    ids_are_indices_ = id_is_index(vertices_[v].id, v);
  }
  if (!ids_are_indices_) {
    index_of_id_.reserve(vertices_.size());
    for (VertexIndex v = 0; v < vertices_.size(); ++v) {
      index_of_id_.emplace(vertices_[v].id, v);
    }
  }
  for (VertexIndex v = 0; v < vertices_.size(); ++v) {
    if (vertices_[v].exit) {
      exits_.push_back(v);
    }
  }
  build_arcs();
}

double Graph::link_length(const Link& link) const {
  if (link.length) {
    return *link.length;
  }
  const Vertex& a = vertices_[link.source];
  const Vertex& b = vertices_[link.target];
  if (a.has_position && b.has_position) {
    return std::hypot(a.x - b.x, a.y - b.y);
  }
  return 1.0;
}

bool Graph::has_link_kinds() const {
  return std::any_of(links_.begin(), links_.end(), [](const Link& link) { return link.kind != LinkKind::walk; });
}

bool Graph::has_floors() const {
  return std::any_of(vertices_.begin(), vertices_.end(), [](const Vertex& vertex) { return vertex.floor.has_value(); });
}

void Graph::build_arcs() {
  arcs_.clear();
  arcs_.reserve(links_.size() * (directed_ ? 1 : 2));
  for (const Link& link : links_) {
    const double length = link_length(link);
    arcs_.push_back(Arc{link.source, link.target, length});
    if (!directed_) {
      arcs_.push_back(Arc{link.target, link.source, length});
    }
  }
  const auto by_ends = [](const Arc& a, const Arc& b) {
    return a.source != b.source ? a.source < b.source : a.target < b.target;
  };
  std::sort(arcs_.begin(), arcs_.end(), by_ends);
  arc_times_.clear();
  if (std::any_of(links_.begin(), links_.end(), [](const Link& link) { return link.time.has_value(); })) {
    // Each arc finds its link's time by its ends (the arcs are sorted, links are not).
    arc_times_.assign(arcs_.size(), std::numeric_limits<double>::quiet_NaN());
    for (const Link& link : links_) {
      if (!link.time) {
        continue;
      }
      for (const Arc end : {Arc{link.source, link.target, 0}, Arc{link.target, link.source, 0}}) {
        const auto found = std::lower_bound(arcs_.begin(), arcs_.end(), end, by_ends);
        if (found != arcs_.end() && found->source == end.source && found->target == end.target) {
          arc_times_[static_cast<std::size_t>(found - arcs_.begin())] = *link.time;
        }
        if (directed_) {
          break;
        }
      }
    }
  }
  const std::size_t n = vertices_.size();
  out_begin_.assign(n + 1, 0);
  in_begin_.assign(n + 1, 0);
  for (const Arc& arc : arcs_) {
    ++out_begin_[arc.source + 1];
    ++in_begin_[arc.target + 1];
  }
  for (std::size_t v = 0; v < n; ++v) {
    out_begin_[v + 1] += out_begin_[v];
    in_begin_[v + 1] += in_begin_[v];
  }
  out_arc_ids_.resize(arcs_.size());
  in_arc_ids_.resize(arcs_.size());
  std::vector<std::uint32_t> in_fill(in_begin_.begin(), in_begin_.end() - 1);
  // Arcs are sorted by source, so the in-lists fill in increasing source order.
  for (ArcIndex a = 0; a < arcs_.size(); ++a) {
    out_arc_ids_[a] = a;
    in_arc_ids_[in_fill[arcs_[a].target]++] = a;
  }
}

std::optional<VertexIndex> Graph::find(std::string_view id) const {
  if (ids_are_indices_) {
    return index_of_index_id(id, vertices_.size());
  }
  const auto found = index_of_id_.find(std::string(id));
  if (found == index_of_id_.end()) {
    return std::nullopt;
  }
  return found->second;
}

std::span<const ArcIndex> Graph::out_arcs(VertexIndex v) const {
  return {out_arc_ids_.data() + out_begin_[v], out_begin_[v + 1] - out_begin_[v]};
}

std::span<const ArcIndex> Graph::in_arcs(VertexIndex v) const {
  return {in_arc_ids_.data() + in_begin_[v], in_begin_[v + 1] - in_begin_[v]};
}

std::optional<ArcIndex> Graph::find_arc(VertexIndex v, VertexIndex w) const {
  const auto arcs = out_arcs(v);
  const auto found = std::lower_bound(arcs.begin(), arcs.end(), w,
                                      [this](ArcIndex a, VertexIndex target) { return arcs_[a].target < target; });
  if (found == arcs.end() || arcs_[*found].target != w) {
    return std::nullopt;
  }
  return *found;
}

namespace {
std::uint64_t pair_key(VertexIndex a, VertexIndex b) { return (static_cast<std::uint64_t>(a) << 32) | b; }
} // namespace

GraphBuilder::GraphBuilder(std::string origin, bool directed) : origin_(std::move(origin)), directed_(directed) {}

GraphBuilder::GraphBuilder(std::string origin, const Graph& base)
    : origin_(std::move(origin)), directed_(base.directed()), vertices_(base.vertices()) {
  for (VertexIndex v = 0; v < vertices_.size() && ids_are_indices_; ++v) {
    ids_are_indices_ = id_is_index(vertices_[v].id, v);
  }
  if (!ids_are_indices_) {
    for (VertexIndex v = 0; v < vertices_.size(); ++v) {
      index_of_id_.emplace(vertices_[v].id, v);
    }
  }
  links_.reserve(base.links().size());
  for (const Link& link : base.links()) {
    add_link_key(link_key(link)); // the base graph has no duplicate
    links_.push_back(link);
  }
}

std::uint64_t GraphBuilder::link_key(const Link& link) const {
  const bool swap = !directed_ && link.target < link.source;
  return swap ? pair_key(link.target, link.source) : pair_key(link.source, link.target);
}

// Records the key of the link about to be appended; false if an earlier link has it.
bool GraphBuilder::add_link_key(std::uint64_t key) {
  if (keys_increasing_ && (links_.empty() || key > last_key_)) {
    last_key_ = key;
    return true;
  }
  if (keys_increasing_) {
    keys_increasing_ = false;
    link_of_pair_.reserve(links_.size() + 1);
    for (std::size_t l = 0; l < links_.size(); ++l) {
      link_of_pair_.emplace(link_key(links_[l]), l);
    }
  }
  return link_of_pair_.emplace(key, links_.size()).second;
}

void GraphBuilder::set_directed(bool directed) {
  if (!links_.empty() && directed != directed_) {
    throw std::logic_error("GraphBuilder::set_directed after links were added");
  }
  directed_ = directed;
}

VertexIndex GraphBuilder::add_vertex(Vertex vertex, std::string_view place) {
  if (vertex.id.empty()) {
    throw InputError(origin_, place, "empty vertex id");
  }
  if (vertex.has_position && !(std::isfinite(vertex.x) && std::isfinite(vertex.y))) {
    throw InputError(origin_, place, "vertex '" + vertex.id + "' has a non-finite coordinate");
  }
  if (vertex.has_position && (std::abs(vertex.x) > kMaxMapCoordinate || std::abs(vertex.y) > kMaxMapCoordinate)) {
    throw InputError(origin_, place,
                     fmt::format("vertex '{}' lies at ({:g}, {:g}), beyond ±{:g} m", vertex.id, vertex.x, vertex.y,
                                 kMaxMapCoordinate));
  }
  if (vertices_.size() >= kNoVertex - 1) {
    throw InputError(origin_, place, "too many vertices");
  }
  const auto index = static_cast<VertexIndex>(vertices_.size());
  if (ids_are_indices_ && !id_is_index(vertex.id, index)) {
    ids_are_indices_ = false;
    index_of_id_.reserve(vertices_.size() + 1);
    for (VertexIndex v = 0; v < vertices_.size(); ++v) {
      index_of_id_.emplace(vertices_[v].id, v);
    }
  }
  if (!ids_are_indices_ && !index_of_id_.emplace(vertex.id, index).second) {
    throw InputError(origin_, place, "duplicate vertex id '" + vertex.id + "'");
  }
  vertices_.push_back(std::move(vertex));
  return index;
}

VertexIndex GraphBuilder::require(std::string_view id, std::string_view place) const {
  if (ids_are_indices_) {
    if (const auto index = index_of_index_id(id, vertices_.size())) {
      return *index;
    }
  } else if (const auto found = index_of_id_.find(std::string(id)); found != index_of_id_.end()) {
    return found->second;
  }
  throw InputError(origin_, place, "unknown vertex id '" + std::string(id) + "'");
}

void GraphBuilder::add_link(std::string_view source_id, std::string_view target_id, const LinkTraits& traits,
                            std::string_view place) {
  const VertexIndex source = require(source_id, place);
  const VertexIndex target = require(target_id, place);
  if (source == target) {
    throw InputError(origin_, place, "self-loop at vertex '" + std::string(source_id) + "'");
  }
  if (traits.length) {
    if (std::string problem = link_length_problem(*traits.length); !problem.empty()) {
      throw InputError(origin_, place, problem);
    }
  }
  if (traits.time) {
    if (std::string problem = link_time_problem(*traits.time); !problem.empty()) {
      throw InputError(origin_, place, problem);
    }
  }
  if (traits.kind == LinkKind::elevator && !traits.time) {
    throw InputError(origin_, place, "an elevator link needs a 'time' (seconds per ride; walking speed does not apply)");
  }
  const Link link{source, target, traits.length, traits.time, traits.kind};
  if (!add_link_key(link_key(link))) {
    throw InputError(origin_, place,
                     "duplicate link '" + std::string(source_id) + "' – '" + std::string(target_id) + "'");
  }
  links_.push_back(link);
}

void GraphBuilder::set_exit(std::string_view id, bool exit, std::string_view place) {
  vertices_[require(id, place)].exit = exit;
}

void GraphBuilder::replace_exits(const std::vector<std::string>& ids, std::string_view place) {
  std::vector<VertexIndex> chosen;
  for (const std::string& id : ids) {
    chosen.push_back(require(id, place));
  }
  for (Vertex& vertex : vertices_) {
    vertex.exit = false;
  }
  for (VertexIndex v : chosen) {
    vertices_[v].exit = true;
  }
}

Graph GraphBuilder::build() && {
  if (vertices_.empty()) {
    throw InputError(origin_, "", "the map has no vertices");
  }
  return Graph(std::move(vertices_), std::move(links_), directed_);
}

namespace {

// Breadth first from `origin`, along the arcs out of each vertex (`forward`) or into it.
std::vector<bool> breadth_first(const Graph& graph, VertexIndex origin, bool forward) {
  std::vector<bool> seen(graph.vertex_count(), false);
  std::deque<VertexIndex> frontier{origin};
  seen[origin] = true;
  while (!frontier.empty()) {
    const VertexIndex v = frontier.front();
    frontier.pop_front();
    for (ArcIndex a : forward ? graph.out_arcs(v) : graph.in_arcs(v)) {
      const VertexIndex w = forward ? graph.arc(a).target : graph.arc(a).source;
      if (!seen[w]) {
        seen[w] = true;
        frontier.push_back(w);
      }
    }
  }
  return seen;
}

} // namespace

std::vector<bool> reachable_from(const Graph& graph, VertexIndex start) { return breadth_first(graph, start, true); }

std::vector<bool> reaching(const Graph& graph, VertexIndex target) { return breadth_first(graph, target, false); }

bool Graph::lengths_are_arcs() const {
  return std::none_of(links_.begin(), links_.end(), [this](const Link& link) {
    return link.length || (vertices_[link.source].has_position && vertices_[link.target].has_position);
  });
}

void require_reachable_exit(const Graph& graph, std::span<const VertexIndex> starts, std::string_view origin,
                            std::string_view place) {
  if (graph.exits().empty()) {
    throw InputError(origin, place, "the map has no exit");
  }
  for (VertexIndex start : starts) {
    const std::vector<bool> seen = reachable_from(graph, start);
    const bool any = std::any_of(graph.exits().begin(), graph.exits().end(), [&](VertexIndex e) { return seen[e]; });
    if (!any) {
      throw InputError(origin, place, "no exit is reachable from the start '" + graph.vertex(start).id + "'");
    }
  }
}

} // namespace hazsim
