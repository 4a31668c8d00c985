#pragma once
//! \file graph.hpp
//! The building map: a directed graph G = (V, A) whose vertices are locations and whose arcs are
//! the possibility to walk from one to another (paper Sec. VIII-A). Maps are written as links;
//! an undirected link becomes two arcs. Vertices keep the id they were written with, so messages
//! and outputs name them as the user does; inside hazsim a vertex is its index 0..|V|−1.
//!
//! Arcs are stored in compressed rows sorted by (source, target), so every traversal visits
//! neighbours in increasing index order: this is what makes planners' tie-breaking deterministic.
//! Memory is O(|V| + |A|); nothing in this module is quadratic in |V|. Maps whose ids are their
//! indices ("0", "1", …, as generated maps have) need no id → index table at all, and links given
//! in increasing (source, target) order need no table of pairs to be checked for duplicates: the
//! tables, some 150 bytes per vertex, are only built for maps that need them.

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace hazsim {

using VertexIndex = std::uint32_t;
using ArcIndex = std::uint32_t;
//! "No vertex": what a planner returns when no exit can be reached.
inline constexpr VertexIndex kNoVertex = std::numeric_limits<VertexIndex>::max();

//! The largest coordinate magnitude and the longest given link length a map may hold, in metres
//! (10¹² m, far beyond any building): with them every derived length, and every sum of lengths
//! and times along a mission, stays a finite number.
inline constexpr double kMaxMapCoordinate = 1e12;
inline constexpr double kMaxLinkLength = 1e12;
//! The longest given link time, in seconds (10¹² s), for the same reason.
inline constexpr double kMaxLinkTime = 1e12;

//! One location of the map.
struct Vertex {
  std::string id;          //!< the id as written in the map file (an integer id as its decimal text)
  bool integer_id = false; //!< written as an integer (kept so that an export writes it back alike)
  bool has_position = false;
  double x = 0, y = 0;     //!< metres, when has_position
  std::optional<int> floor;
  std::string room;        //!< e.g. "Cafe", "H2"; empty when unknown
  bool exit = false;       //!< reaching this vertex alive ends the mission successfully
};

//! What a link is in the building: walked along a floor, a flight of stairs, or an elevator ride.
//! The kind says how a link is drawn and reported; how long it takes is its time (below).
enum class LinkKind : std::uint8_t { walk = 0, stairs = 1, elevator = 2 };

//! "walk", "stairs", "elevator".
std::string_view link_kind_name(LinkKind kind);
//! The kind with this name, if any.
std::optional<LinkKind> link_kind_named(std::string_view name);
//! The names a kind may have, as the messages about a wrong one list them.
inline constexpr std::string_view kLinkKindChoices = "\"walk\", \"stairs\" or \"elevator\"";

//! How a link is written besides its ends: every field is optional in a file.
struct LinkTraits {
  std::optional<double> length; //!< metres; otherwise derived (see Graph::link_length)
  std::optional<double> time;   //!< seconds to take the link whatever the walking speed; otherwise length / speed
  LinkKind kind = LinkKind::walk;
};

//! Why a given length or time cannot be used ("is not finite", "is negative", …), or empty when
//! it can; every map reader checks with these, so that each says the same.
std::string link_length_problem(double length);
std::string link_time_problem(double time);

//! One link as written: an undirected link is walked both ways, a directed one from source to target.
struct Link {
  VertexIndex source = 0;
  VertexIndex target = 0;
  std::optional<double> length{}; //!< given in the file; otherwise derived (see Graph::link_length)
  std::optional<double> time{};   //!< given in the file: seconds, at any walking speed (an elevator ride)
  LinkKind kind = LinkKind::walk;
};

//! An arc: a link walked in one direction.
struct Arc {
  VertexIndex source = 0;
  VertexIndex target = 0;
  double length = 1;
};

//! A number no other Graph object of this process has had: each construction, copy, move and
//! assignment takes a new one. Caches keyed by a graph compare it (graph_identity.hpp) instead
//! of the graph's arcs, in O(1): a new Graph at a destroyed one's address still differs.
class GraphSerial {
public:
  GraphSerial() : value_(next()) {}
  GraphSerial(const GraphSerial&) : value_(next()) {}
  GraphSerial(GraphSerial&&) noexcept : value_(next()) {}
  GraphSerial& operator=(const GraphSerial&) {
    value_ = next();
    return *this;
  }
  GraphSerial& operator=(GraphSerial&&) noexcept {
    value_ = next();
    return *this;
  }
  ~GraphSerial() = default;
  std::uint64_t value() const { return value_; }

private:
  static std::uint64_t next();
  std::uint64_t value_;
};

class Graph {
public:
  //! Builds a graph from checked vertices and links (use GraphBuilder, which checks them).
  Graph(std::vector<Vertex> vertices, std::vector<Link> links, bool directed);
  Graph() = default;

  std::size_t vertex_count() const { return vertices_.size(); }
  std::size_t arc_count() const { return arcs_.size(); }
  bool directed() const { return directed_; }

  const Vertex& vertex(VertexIndex v) const { return vertices_[v]; }
  const std::vector<Vertex>& vertices() const { return vertices_; }
  const std::vector<Link>& links() const { return links_; }
  const Arc& arc(ArcIndex a) const { return arcs_[a]; }

  //! The vertex written with this id, if any.
  std::optional<VertexIndex> find(std::string_view id) const;

  //! Arcs leaving v, sorted by target index.
  std::span<const ArcIndex> out_arcs(VertexIndex v) const;
  //! Arcs entering v, sorted by source index (the reversed graph, for searches from the exits).
  std::span<const ArcIndex> in_arcs(VertexIndex v) const;
  //! The arc v → w, if there is one.
  std::optional<ArcIndex> find_arc(VertexIndex v, VertexIndex w) const;

  bool is_exit(VertexIndex v) const { return vertices_[v].exit; }
  //! Exit vertices in increasing index order.
  const std::vector<VertexIndex>& exits() const { return exits_; }

  //! This object's serial (GraphSerial): equal for one object, unequal for any two.
  std::uint64_t serial() const { return serial_.value(); }

  //! A link's length: the given length, else the Euclidean distance of its end points when both
  //! have positions, else 1 (a map without geometry counts hops). Floors are not a distance: give
  //! stairs an explicit length.
  double link_length(const Link& link) const;

  //! How long the team takes to go along arc a at `speed` m/s: its link's time when one is given,
  //! else length / speed. Every mission clock, forecast and horizon goes through here.
  double arc_time(ArcIndex a, double speed) const {
    return arc_times_.empty() || std::isnan(arc_times_[a]) ? arcs_[a].length / speed : arc_times_[a];
  }
  //! The length a planner minimises for arc a: its length, or for a link with a time the distance
  //! walked at `speed` in that time (so that "shortest" means soonest on stairs and elevators too).
  double planning_length(ArcIndex a, double speed) const {
    return arc_times_.empty() || std::isnan(arc_times_[a]) ? arcs_[a].length : arc_times_[a] * speed;
  }
  //! True when some link has a time of its own.
  bool has_link_times() const { return !arc_times_.empty(); }
  //! True when some link is stairs or an elevator.
  bool has_link_kinds() const;
  //! Some vertex has a floor (a map of one floor may give none).
  bool has_floors() const;

  //! True when no link has a length of its own: none is given and no link joins two vertices with
  //! coordinates, so every arc counts 1 and "length" means arcs (a map of ids and links only).
  bool lengths_are_arcs() const;

private:
  void build_arcs();

  std::vector<Vertex> vertices_;
  bool ids_are_indices_ = true; // every vertex v has the id "v": find() needs no table
  std::vector<Link> links_;
  bool directed_ = false;
  std::vector<Arc> arcs_;               // sorted by (source, target)
  std::vector<double> arc_times_;       // per arc its link's time, NaN if none; empty when no link has one
  std::vector<std::uint32_t> out_begin_; // per vertex, plus one past the end
  std::vector<ArcIndex> out_arc_ids_;
  std::vector<std::uint32_t> in_begin_;
  std::vector<ArcIndex> in_arc_ids_;
  std::vector<VertexIndex> exits_;
  std::unordered_map<std::string, VertexIndex> index_of_id_; // empty while ids_are_indices_
  GraphSerial serial_;
};

//! Assembles a graph from vertices and links read from a file, checking every element as it
//! comes: each problem is an InputError naming `origin` (the file) and the element's `place`.
class GraphBuilder {
public:
  GraphBuilder(std::string origin, bool directed);
  //! Starts from an existing graph, to add vertices and links to it (scenario map additions).
  GraphBuilder(std::string origin, const Graph& base);

  //! Rejects a duplicate id and coordinates that are not finite or beyond ±kMaxMapCoordinate.
  VertexIndex add_vertex(Vertex vertex, std::string_view place);
  //! Rejects unknown ids, self-loops, a duplicate link and a length that is not finite, negative
  //! or above kMaxLinkLength.
  void add_link(std::string_view source_id, std::string_view target_id, std::optional<double> length,
                std::string_view place) {
    add_link(source_id, target_id, LinkTraits{length, std::nullopt, LinkKind::walk}, place);
  }
  //! As above, with a time (finite, ≥ 0, at most kMaxLinkTime) and a kind; an elevator needs a time.
  void add_link(std::string_view source_id, std::string_view target_id, const LinkTraits& traits,
                std::string_view place);
  //! Sets whether links are arcs one way only; only before the first link is added (a streaming
  //! reader may learn it late).
  void set_directed(bool directed);
  //! Marks the vertex with this id as an exit (or not).
  void set_exit(std::string_view id, bool exit, std::string_view place);
  //! Makes exactly these ids the exits.
  void replace_exits(const std::vector<std::string>& ids, std::string_view place);

  std::size_t vertex_count() const { return vertices_.size(); }
  //! The vertex with this id; an InputError at `place` if there is none.
  VertexIndex require(std::string_view id, std::string_view place) const;

  //! The graph; an empty map is an InputError.
  Graph build() &&;

private:
  std::string origin_;
  bool directed_;
  std::vector<Vertex> vertices_;
  std::vector<Link> links_;
  // The id table is built only once an id is not its index; the pair table only once a link's
  // pair key is not above the previous one (until then, increasing keys cannot repeat).
  bool ids_are_indices_ = true;
  std::unordered_map<std::string, VertexIndex> index_of_id_;
  bool keys_increasing_ = true;
  std::uint64_t last_key_ = 0;
  std::unordered_map<std::uint64_t, std::size_t> link_of_pair_; // (min, max) or (source, target) → link
  std::uint64_t link_key(const Link& link) const;
  bool add_link_key(std::uint64_t key);
};

//! Vertices reachable from `start` along arcs (breadth first), as a membership mask.
std::vector<bool> reachable_from(const Graph& graph, VertexIndex start);
//! Vertices from which `target` is reachable along arcs (breadth first over the reversed arcs).
std::vector<bool> reaching(const Graph& graph, VertexIndex target);

//! Throws InputError(origin, place, …) unless some exit is reachable from every start.
void require_reachable_exit(const Graph& graph, std::span<const VertexIndex> starts, std::string_view origin,
                            std::string_view place);

} // namespace hazsim
