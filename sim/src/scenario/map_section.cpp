// The `[map]` section of a scenario: which map, and what the scenario adds to it.

#include "scenario_sections.hpp"

#include <fmt/format.h>

namespace hazsim::scenario_sections {
namespace {

Vertex vertex_from_table(TomlTableReader& reader) {
  Vertex vertex;
  const toml::node& id = reader.require("id");
  vertex.id = reader.vertex_id(id, "id");
  vertex.integer_id = id.is_integer();
  const toml::node* x = reader.get("x");
  const toml::node* y = reader.get("y");
  if ((x == nullptr) != (y == nullptr)) {
    reader.fail_at(reader.table_line(), x ? "y" : "x", "give both x and y, or neither");
  }
  if (x) {
    vertex.has_position = true;
    vertex.x = reader.number(*x, "x");
    vertex.y = reader.number(*y, "y");
  }
  if (const toml::node* floor = reader.get("floor")) {
    vertex.floor = static_cast<int>(reader.integer(*floor, "floor", -1000, 1000));
  }
  vertex.room = reader.text_or("room", "");
  if (const toml::node* exit = reader.get("exit")) {
    vertex.exit = reader.flag(*exit, "exit");
  }
  reader.finish();
  return vertex;
}

// Calls `read(entry_reader)` for every table of the array `key` ([[map.vertices]], [[map.links]]).
template <class Read> std::size_t for_each_entry(TomlTableReader& map, std::string_view key, Read&& read) {
  const toml::node* node = map.get(key);
  if (!node) {
    return 0;
  }
  std::vector<TomlTableReader> entries = map.tables(*node, key);
  for (TomlTableReader& entry : entries) {
    read(entry);
  }
  return entries.size();
}

} // namespace

Graph read_map(TomlTableReader& map, const MapResolver& resolve, std::string& source, std::string& content_key) {
  MapReference reference;
  const toml::node& file = map.require("file");
  reference.scenario_file = map.file_of(file);
  reference.edges_scenario_file = reference.scenario_file;
  reference.file = map.text(file, "file");
  reference.file_place = map.place(toml_line(file), "file");
  if (const toml::node* edges = map.get("edges")) {
    reference.edges = map.text(*edges, "edges");
    reference.edges_scenario_file = map.file_of(*edges);
    reference.edges_place = map.place(toml_line(*edges), "edges");
  }
  ResolvedMap base = resolve(reference);
  source = std::move(base.source);
  content_key = std::move(base.content_key);
  if (!map.table().get("vertices") && !map.table().get("links")) {
    map.finish();
    return std::move(base.graph); // nothing added: the map as read, not built a second time
  }
  // The additions' messages name the file of [[map.vertices]] (else [[map.links]]): with `extends`
  // the two lists may come from different files, and the builder names one.
  const toml::node* additions = map.table().get("vertices") ? map.table().get("vertices") : map.table().get("links");
  GraphBuilder builder(additions ? map.file_of(*additions) : map.file(), base.graph);
  const std::size_t added_vertices = for_each_entry(map, "vertices", [&](TomlTableReader& entry) {
    builder.add_vertex(vertex_from_table(entry), entry.place(entry.table_line(), ""));
  });
  const std::size_t added_links = for_each_entry(map, "links", [&](TomlTableReader& entry) {
    const std::string source_id = entry.vertex_id(entry.require("source"), "source");
    const std::string target_id = entry.vertex_id(entry.require("target"), "target");
    LinkTraits traits;
    if (const toml::node* node = entry.get("length")) {
      traits.length = entry.number(*node, "length");
    }
    if (const toml::node* node = entry.get("time")) {
      traits.time = entry.number(*node, "time");
    }
    if (const toml::node* node = entry.get("kind")) {
      const auto kind = link_kind_named(entry.text(*node, "kind"));
      if (!kind) {
        entry.fail(*node, "kind", fmt::format("must be {}", kLinkKindChoices));
      }
      traits.kind = *kind;
    }
    entry.finish();
    builder.add_link(source_id, target_id, traits, entry.place(entry.table_line(), ""));
  });
  map.finish();
  if (added_vertices + added_links > 0) {
    source += fmt::format("; the scenario adds {} vertices and {} links", added_vertices, added_links);
  }
  return std::move(builder).build();
}

} // namespace hazsim::scenario_sections
