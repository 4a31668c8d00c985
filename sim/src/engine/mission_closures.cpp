#include "hazsim/engine/mission_closures.hpp"

#include "hazsim/engine/world.hpp"
#include "hazsim/map/hop_distances.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim {

MissionClosures::MissionClosures(const Experiment& experiment, const World& world, MissionWorkspace& workspace,
                                 bool knows_map)
    : graph_(experiment.graph()), spec_(experiment.scenario().hazard), world_(world), work_(workspace),
      knows_map_(knows_map), active_(spec_.has_closures()) {
  if (!active_) {
    return;
  }
  work_.closed.assign(graph_.vertex_count(), 0);
  work_.known_closed.assign(graph_.vertex_count(), 0);
  work_.closed_arcs.assign(graph_.arc_count(), 0);
  work_.known_closed_arcs.assign(graph_.arc_count(), 0);
}

bool MissionClosures::close(std::uint32_t index) {
  const ClosureSpec& closure = spec_.closures[world_.hazard.closures[index].closure];
  closed_since_search_ = true;
  const bool learns = closure.told || knows_map_;
  if (closure.target != ClosureTarget::link) {
    work_.closed[closure.vertex] = 1;
    if (learns) {
      learn_vertex(closure.vertex);
    }
    return learns;
  }
  for (const ArcIndex arc : link_arcs(graph_, closure)) {
    work_.closed_arcs[arc] = 1;
    if (learns) {
      learn_arc(arc);
    }
  }
  return learns;
}

std::vector<ArcIndex> link_arcs(const Graph& graph, const ClosureSpec& closure) {
  // A link closes both ways: an undirected map's two arcs, a directed map's one or two.
  std::vector<ArcIndex> arcs;
  for (const auto& [from, to] : {std::pair{closure.vertex, closure.other}, std::pair{closure.other, closure.vertex}}) {
    if (const std::optional<ArcIndex> arc = graph.find_arc(from, to)) {
      arcs.push_back(*arc);
    }
  }
  return arcs;
}

void MissionClosures::learn_vertex(VertexIndex v) {
  if (!work_.known_closed[v]) {
    work_.known_closed[v] = 1;
    learnt_ = true;
    recent_.push_back(graph_.vertex(v).id); // rare: each vertex is learnt closed once
  }
}

void MissionClosures::learn_arc(ArcIndex a) {
  if (!work_.known_closed_arcs[a]) {
    work_.known_closed_arcs[a] = 1;
    learnt_ = true;
    const Arc& arc = graph_.arc(a);
    recent_.push_back(fmt::format("{}→{}", graph_.vertex(arc.source).id, graph_.vertex(arc.target).id));
  }
}

void MissionClosures::observe_vertex(VertexIndex v) {
  if (active_ && work_.closed[v]) {
    learn_vertex(v);
  }
}

void MissionClosures::observe_links_at(VertexIndex v) {
  if (!active_) {
    return;
  }
  for (const ArcIndex a : graph_.out_arcs(v)) {
    if (work_.closed_arcs[a]) {
      learn_arc(a);
    }
  }
}

void MissionClosures::find_shut(ArcIndex a) {
  if (work_.closed_arcs[a]) {
    learn_arc(a);
  }
  observe_vertex(graph_.arc(a).target);
}

bool MissionClosures::arc_shut(ArcIndex a) const {
  return active_ && (work_.closed_arcs[a] || work_.closed[graph_.arc(a).target]);
}

bool MissionClosures::exit_reachable_from(VertexIndex v) {
  if (!active_) {
    return true;
  }
  if (!closed_since_search_ && searched_from_ == v) {
    return reachable_;
  }
  // Over what is open now; closures are permanent, so a "no" stays a "no".
  reachable_ = exit_reachable_along(graph_, v, [this](ArcIndex a) { return !arc_shut(a); });
  closed_since_search_ = false;
  searched_from_ = v;
  return reachable_;
}

bool MissionClosures::take_learnt() {
  const bool learnt = learnt_;
  learnt_ = false;
  return learnt;
}

std::string MissionClosures::recent_text() const { return fmt::format("{}", fmt::join(recent_, " ")); }

std::span<const std::uint8_t> MissionClosures::known_vertices() const {
  return active_ ? std::span<const std::uint8_t>(work_.known_closed) : std::span<const std::uint8_t>();
}

std::span<const std::uint8_t> MissionClosures::known_arcs() const {
  return active_ ? std::span<const std::uint8_t>(work_.known_closed_arcs) : std::span<const std::uint8_t>();
}

} // namespace hazsim
