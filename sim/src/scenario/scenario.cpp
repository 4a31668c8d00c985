#include "hazsim/scenario/scenario.hpp"

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/io/toml_table_reader.hpp"

#include "hazsim/scenario/scenario_keys.hpp"

#include "scenario_sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace hazsim {
namespace fs = std::filesystem;
using namespace scenario_sections;

namespace {

// [map], then `exits`, `start` and `step_cap`, which name its vertices.
void read_map_and_places(TomlTableReader& reader, const MapResolver& resolve, Scenario& scenario) {
  TomlTableReader map(reader.subtable(reader.require("map"), "map"), "map", reader.file());
  Graph graph = scenario_sections::read_map(map, resolve, scenario.map_source, scenario.map_content_key);
  if (const toml::node* exits = reader.get("exits")) {
    GraphBuilder builder(reader.file_of(*exits), graph);
    builder.replace_exits(read_vertex_ids(reader, *exits, "exits"), reader.place(toml_line(*exits), "exits"));
    graph = std::move(builder).build();
  }
  scenario.graph = std::move(graph);
  if (scenario.graph.exits().empty()) {
    // Said before the starts are checked, so that the message points at what is missing.
    throw InputError(reader.file(), "exits",
                     "the map marks no exit and the scenario names none: add `exits = [id, …]` (before the first "
                     "table), or mark exits in the map (\"exit\": true in node-link JSON)");
  }
  const toml::node& start = reader.require("start");
  scenario.starts = find_vertices(reader, scenario.graph, start, "start", read_vertex_ids(reader, start, "start"));
  require_reachable_exit(scenario.graph, scenario.starts, reader.file_of(start), reader.place(toml_line(start), "start"));
}

void read_fusion(TomlTableReader& root, Scenario& scenario) {
  const toml::node* node = root.get("fusion");
  if (!node) {
    return;
  }
  TomlTableReader fusion(root.subtable(*node, "fusion"), "fusion", root.file());
  if (const toml::node* floor = fusion.get("likelihood_floor")) {
    scenario.fusion.likelihood_floor = fusion.number(*floor, "likelihood_floor");
    if (!(scenario.fusion.likelihood_floor > 0 && scenario.fusion.likelihood_floor < 1)) {
      fusion.fail(*floor, "likelihood_floor", "must lie in (0, 1)");
    }
  }
  fusion.finish();
}

} // namespace

Scenario parse_scenario(const ScenarioSource& source, const PlannerRegistry& registry, const MapResolver& resolve_map) {
  Scenario scenario;
  scenario.file = source.file;
  scenario.text = source.text;
  TomlTableReader reader(source.table, "", source.file);
  scenario.name = reader.text_or("name", source.file.stem().string());
  scenario.description = reader.text_or("description", "");
  read_scenario_keys(reader, scenario, false);
  read_map_and_places(reader, resolve_map, scenario);
  read_scenario_keys(reader, scenario, true);
  read_segments(reader, scenario);
  read_planners(reader, registry, scenario);
  read_fusion(reader, scenario);
  read_hazard(reader, scenario);
  reader.finish();
  return scenario;
}

Scenario parse_scenario(const std::string& text, const fs::path& file, const PlannerRegistry& registry,
                        const MapResolver& resolve_map) {
  return parse_scenario(scenario_source(text, file), registry, resolve_map);
}

std::string_view length_unit(const Scenario& scenario) { return scenario.graph.lengths_are_arcs() ? "arcs" : "m"; }

std::string_view time_unit(const Scenario& scenario) {
  if (!scenario.graph.lengths_are_arcs()) {
    return "s";
  }
  return scenario.speed == 1.0 ? "arcs" : "arcs/speed";
}

void check_override(const TomlTableReader& reader, std::string_view key, const toml::node& node) {
  const ScenarioKey* declared = find_scenario_key(key);
  if (declared == nullptr || !declared->overridable) {
    throw std::invalid_argument("check_override: '" + std::string(key) + "' cannot be overridden");
  }
  Scenario scratch;
  declared->read(reader, &node, scratch);
}

bool scenario_needs_vision(const Scenario& scenario) {
  return std::any_of(scenario.planners.begin(), scenario.planners.end(), [](const PlannerSpec& planner) {
    return std::any_of(planner.modalities.begin(), planner.modalities.end(),
                       [](const Modality& modality) { return modality.uses_vision(); });
  });
}

bool scenario_needs_tempering(const Scenario& scenario) {
  return std::any_of(scenario.planners.begin(), scenario.planners.end(), [](const PlannerSpec& planner) {
    return std::any_of(planner.modalities.begin(), planner.modalities.end(),
                       [](const Modality& modality) { return modality.tempered(); });
  });
}

bool scenario_needs_language(const Scenario& scenario) {
  return std::any_of(scenario.planners.begin(), scenario.planners.end(), [](const PlannerSpec& planner) {
    return std::any_of(planner.modalities.begin(), planner.modalities.end(),
                       [](const Modality& modality) { return modality.uses_language(); });
  });
}

void apply_precision_target(Scenario& scenario) {
  if (scenario.precision) {
    scenario.runs = scenario.max_runs.value_or(sequence_runs_for(*scenario.precision));
  }
}

} // namespace hazsim
