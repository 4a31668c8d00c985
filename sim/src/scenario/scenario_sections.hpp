#pragma once
//! \file scenario_sections.hpp
//! The readers of a scenario file's sections, one per file, shared by parse_scenario (private to
//! the scenario module). Each reads its keys through a TomlTableReader, so unknown keys and bad
//! values are reported at their lines.

#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/map_source.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace hazsim::scenario_sections {

//! `[map]`: the base map (through `resolve`) and the scenario's added vertices and links.
Graph read_map(TomlTableReader& map, const MapResolver& resolve, std::string& source, std::string& content_key);

//! One id or an array of ids, none twice.
std::vector<std::string> read_vertex_ids(TomlTableReader& reader, const toml::node& node, std::string_view key);
//! The indices of those ids in `graph`; an unknown id is an error at `key`.
std::vector<VertexIndex> find_vertices(const TomlTableReader& reader, const Graph& graph, const toml::node& node,
                                       std::string_view key, const std::vector<std::string>& ids);

//! `[[segments]]`: every vertex in exactly one segment (scenario.graph must be set).
void read_segments(TomlTableReader& root, Scenario& scenario);

//! `[hazard]` (after the segments, which `[[hazard.segments]]` names): absent, the static model.
void read_hazard(TomlTableReader& root, Scenario& scenario);

//! `[[planners]]`, checked against the registry's declarations, and the `baseline` key.
void read_planners(TomlTableReader& root, const PlannerRegistry& registry, Scenario& scenario);


} // namespace hazsim::scenario_sections
