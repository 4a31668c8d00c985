#pragma once
//! \file mission_closures.hpp
//! What has closed during one mission, and what of it the team knows (docs/semantics.md §3.8). A
//! closed vertex cannot be entered and a closed link cannot be set out on, from the moment they
//! close. The team learns of a closure when it observes the vertex, stands at one end of the link,
//! finds it shut as it tries to go through, or at once when the closure is `told` (or its modality
//! knows the whole map). The state lives in the mission's workspace; this class is its rules.

#include "hazsim/engine/mission.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hazsim {

class Experiment;
struct World;

//! The arcs a link closure shuts (both directions, those the map has); none for a vertex or exit.
std::vector<ArcIndex> link_arcs(const Graph& graph, const ClosureSpec& closure);

class MissionClosures {
public:
  //! Opens everything (when the scenario has closures; otherwise nothing is kept and every
  //! question answers "open").
  MissionClosures(const Experiment& experiment, const World& world, MissionWorkspace& workspace, bool knows_map);

  bool active() const { return active_; }
  //! Timeline closure `index` takes effect: what it shuts is closed from now on. Returns true when
  //! the team learns of it at once (told, or a modality that knows the map).
  bool close(std::uint32_t index);
  //! The team observes vertex v (it is in sensing range): it learns whether v is closed.
  void observe_vertex(VertexIndex v);
  //! The team stands at v: it sees which of v's links are closed.
  void observe_links_at(VertexIndex v);
  //! The team tried arc a and found it shut (its link, or its target, closed): it learns so.
  void find_shut(ArcIndex a);

  bool vertex_closed(VertexIndex v) const { return active_ && work_.closed[v]; }
  bool arc_closed(ArcIndex a) const { return active_ && work_.closed_arcs[a]; }
  //! Whether arc a cannot be walked now: its link or its target is closed.
  bool arc_shut(ArcIndex a) const;
  bool knows_vertex_closed(VertexIndex v) const { return active_ && work_.known_closed[v]; }
  bool knows_arc_closed(ArcIndex a) const { return active_ && work_.known_closed_arcs[a]; }

  //! Some exit can still be reached from v through open vertices and links (v itself may be closed:
  //! the team is inside it). Searches only after something closed since the last answer.
  bool exit_reachable_from(VertexIndex v);

  //! The team learnt of a closure since the last take_learnt(); resets the flag.
  bool take_learnt();
  //! Starts the list of what the team learns of from here on (for the trace of one observation).
  void forget_recent() { recent_.clear(); }
  //! "54 1→2": what the team learnt of since forget_recent(), vertex ids and arcs.
  std::string recent_text() const;

  //! What the planner's query shows: empty spans when the scenario has no closures.
  std::span<const std::uint8_t> known_vertices() const;
  std::span<const std::uint8_t> known_arcs() const;

private:
  void learn_vertex(VertexIndex v);
  void learn_arc(ArcIndex a);

  const Graph& graph_;
  const HazardSpec& spec_;
  const World& world_;
  MissionWorkspace& work_;
  const bool knows_map_;
  const bool active_;
  bool learnt_ = false;
  std::vector<std::string> recent_;
  bool closed_since_search_ = true;
  VertexIndex searched_from_ = kNoVertex;
  bool reachable_ = true;
};

} // namespace hazsim
