// The `[[segments]]` of a scenario: hazard segments, their vertices and scene pools.

#include "scenario_sections.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <set>

namespace hazsim::scenario_sections {
namespace {

// `rooms = ["A", …]`: every vertex whose room is one of these (a map from a floor plan names each
// room's vertex so; the school's and the generated buildings' vertices carry their rooms too).
std::vector<VertexIndex> vertices_in_rooms(TomlTableReader& reader, const Graph& graph, const toml::node& node) {
  const toml::array& list = reader.array(node, "rooms");
  std::vector<VertexIndex> vertices;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string room = reader.text(list[i], indexed_key("rooms", i));
    const std::size_t before = vertices.size();
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      if (graph.vertex(v).room == room) {
        vertices.push_back(v);
      }
    }
    if (vertices.size() == before) {
      reader.fail(list[i], indexed_key("rooms", i), "no vertex of the map is in room '" + room + "'");
    }
  }
  return vertices;
}

SegmentSpec read_segment(TomlTableReader& reader, const Graph& graph, bool& takes_remaining) {
  SegmentSpec segment;
  segment.line = reader.table_line();
  segment.file = reader.file();
  segment.name = reader.text(reader.require("name"), "name");
  const toml::node* rooms = reader.get("rooms");
  const toml::node* listed = reader.get("vertices");
  if ((rooms == nullptr) == (listed == nullptr)) {
    reader.fail_at(reader.table_line(), rooms ? "rooms" : "vertices",
                   rooms ? "give 'vertices' or 'rooms', not both" : "give 'vertices' (ids or \"remaining\") or 'rooms'");
  }
  takes_remaining = listed && listed->is_string() && listed->as_string()->get() == "remaining";
  if (rooms) {
    segment.vertices = vertices_in_rooms(reader, graph, *rooms);
  } else if (!takes_remaining) {
    if (listed->is_string()) {
      reader.fail(*listed, "vertices", "must be an array of vertex ids or \"remaining\"");
    }
    segment.vertices = find_vertices(reader, graph, *listed, "vertices", read_vertex_ids(reader, *listed, "vertices"));
  }
  segment.vertices_line = toml_line(rooms ? *rooms : *listed);
  const toml::node& scenes = reader.require("scenes");
  const toml::array& list = reader.array(scenes, "scenes");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string scene = reader.text(list[i], indexed_key("scenes", i));
    if (scene.find('/') == std::string::npos) {
      reader.fail(list[i], indexed_key("scenes", i), "a scene is named \"movie/scene\", e.g. \"Titanic/InitialHit_142\"");
    }
    if (std::find(segment.scenes.begin(), segment.scenes.end(), scene) != segment.scenes.end()) {
      reader.fail(list[i], indexed_key("scenes", i), "scene '" + scene + "' is listed twice");
    }
    segment.scenes.push_back(scene);
    segment.scene_lines.push_back(toml_line(list[i]));
  }
  reader.finish();
  return segment;
}

// Assigns every vertex to exactly one segment.
std::vector<std::uint32_t> assign_segments(std::vector<SegmentSpec>& segments, std::optional<std::size_t> remaining,
                                           const Graph& graph, const std::string& file) {
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> segment_of(graph.vertex_count(), none);
  for (std::uint32_t s = 0; s < segments.size(); ++s) {
    for (VertexIndex v : segments[s].vertices) {
      if (segment_of[v] != none) {
        throw InputError(segments[s].file, fmt::format("line {} (segments[{}].vertices)", segments[s].vertices_line, s),
                         fmt::format("vertex '{}' is already in segment '{}'", graph.vertex(v).id,
                                     segments[segment_of[v]].name));
      }
      segment_of[v] = s;
    }
  }
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    if (segment_of[v] != none) {
      continue;
    }
    if (!remaining) {
      throw InputError(file, "segments",
                       fmt::format("vertex '{}' is in no segment (add it to one, or give one segment "
                                   "vertices = \"remaining\")",
                                   graph.vertex(v).id));
    }
    segment_of[v] = static_cast<std::uint32_t>(*remaining);
    segments[*remaining].vertices.push_back(v);
  }
  return segment_of;
}

} // namespace

std::vector<std::string> read_vertex_ids(TomlTableReader& reader, const toml::node& node, std::string_view key) {
  std::vector<std::string> ids;
  if (node.is_array()) {
    const toml::array& list = reader.array(node, key);
    for (std::size_t i = 0; i < list.size(); ++i) {
      ids.push_back(reader.vertex_id(list[i], indexed_key(key, i)));
    }
  } else {
    ids.push_back(reader.vertex_id(node, key));
  }
  std::set<std::string> seen;
  for (const std::string& id : ids) {
    if (!seen.insert(id).second) {
      reader.fail(node, key, "vertex '" + id + "' is listed twice");
    }
  }
  return ids;
}

std::vector<VertexIndex> find_vertices(const TomlTableReader& reader, const Graph& graph, const toml::node& node,
                                       std::string_view key, const std::vector<std::string>& ids) {
  std::vector<VertexIndex> vertices;
  for (const std::string& id : ids) {
    const auto v = graph.find(id);
    if (!v) {
      reader.fail(node, key, "unknown vertex id '" + id + "'");
    }
    vertices.push_back(*v);
  }
  return vertices;
}

void read_segments(TomlTableReader& root, Scenario& scenario) {
  std::optional<std::size_t> remaining;
  for (TomlTableReader& reader : root.tables(root.require("segments"), "segments")) {
    bool takes_remaining = false;
    SegmentSpec segment = read_segment(reader, scenario.graph, takes_remaining);
    for (const SegmentSpec& other : scenario.segments) {
      if (other.name == segment.name) {
        reader.fail_at(segment.line, "name", "segment name '" + segment.name + "' is used twice");
      }
    }
    if (takes_remaining) {
      if (remaining) {
        reader.fail_at(segment.line, "vertices", "only one segment may take the \"remaining\" vertices");
      }
      remaining = scenario.segments.size(); // the index this segment is about to take
    }
    scenario.segments.push_back(std::move(segment));
  }
  scenario.segment_of_vertex = assign_segments(scenario.segments, remaining, scenario.graph, root.file());
}

} // namespace hazsim::scenario_sections
