#include "hazsim/scenario/scenario.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/io/toml_table_reader.hpp"

#include "scenario_sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

namespace hazsim {
namespace fs = std::filesystem;
using namespace scenario_sections;

namespace {

constexpr std::int64_t kMaxRuns = 1'000'000'000'000; // 10¹²: far beyond any sweep, far below overflow

std::vector<int> read_taus(TomlTableReader& reader) {
  const toml::node& node = reader.require("taus");
  const toml::array& list = reader.array(node, "taus");
  std::vector<int> taus;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const int tau = static_cast<int>(reader.integer(list[i], indexed_key("taus", i), 1, kDangerLevels));
    if (std::find(taus.begin(), taus.end(), tau) != taus.end()) {
      reader.fail(list[i], indexed_key("taus", i), fmt::format("τ = {} is listed twice", tau));
    }
    taus.push_back(tau);
  }
  return taus;
}

// `prior`: "uniform", "test-mean", "train+val", or five positive numbers (normalised).
PriorSpec read_prior(const TomlTableReader& reader, const toml::node& node) {
  if (node.is_string()) {
    const std::string name = reader.choice(node, "prior", {"uniform", "test-mean", "train+val"});
    return *parse_named_prior(name);
  }
  if (!node.is_array()) {
    reader.fail(node, "prior", "must be \"uniform\", \"test-mean\", \"train+val\" or an array of five positive "
                               "numbers, not " + toml_type_name(node));
  }
  const toml::array& list = reader.array(node, "prior");
  if (list.size() != kDangerLevels) {
    reader.fail(node, "prior", fmt::format("an array prior needs five numbers p1..p5, not {}", list.size()));
  }
  DangerPmf values{};
  for (std::size_t d = 0; d < list.size(); ++d) {
    values[d] = reader.number(list[d], indexed_key("prior", d));
  }
  const auto prior = prior_from_values(values);
  if (!prior) {
    reader.fail(node, "prior", "every p_d must be positive (a zero would rule a level out whatever is observed)");
  }
  return *prior;
}

WorldModel read_world(const TomlTableReader& reader, const toml::node& node) {
  return reader.choice(node, "world", kWorldModelWords);
}

ImageDraw read_images(const TomlTableReader& reader, const toml::node& node) {
  return reader.choice(node, "images", kImageDrawWords);
}

std::uint32_t read_sensing_range(const TomlTableReader& reader, const toml::node& node) {
  return static_cast<std::uint32_t>(reader.integer(node, "sensing_range", 1, kMaxSensingRange));
}

// The keys that say how runs are drawn and what is kept: seed, runs, taus, world, images, records, speed.
void read_run_settings(TomlTableReader& reader, Scenario& scenario) {
  scenario.seed = static_cast<std::uint64_t>(reader.integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
  scenario.runs = static_cast<std::uint64_t>(reader.integer("runs", 1, kMaxRuns));
  scenario.taus = read_taus(reader);
  if (const toml::node* world = reader.get("world")) {
    scenario.world = read_world(reader, *world);
  }
  if (const toml::node* images = reader.get("images")) {
    scenario.images = read_images(reader, *images);
  }
  if (const toml::node* records = reader.get("records")) {
    scenario.records = reader.choice(*records, "records", kRecordsModeWords);
  }
  if (const toml::node* range = reader.get("sensing_range")) {
    scenario.sensing_range = read_sensing_range(reader, *range);
  }
  if (const toml::node* prior = reader.get("prior")) {
    scenario.prior = read_prior(reader, *prior);
  }
  if (const toml::node* speed = reader.get("speed")) {
    scenario.speed = reader.number(*speed, "speed");
    if (!(scenario.speed > 0)) {
      reader.fail(*speed, "speed", "must be positive");
    }
  }
}

// [map], then `exits`, `start` and `step_cap`, which name its vertices.
void read_map_and_places(TomlTableReader& reader, const MapResolver& resolve, Scenario& scenario) {
  TomlTableReader map(reader.subtable(reader.require("map"), "map"), "map", reader.file());
  Graph graph = scenario_sections::read_map(map, resolve, scenario.map_source);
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
  scenario.step_cap = static_cast<std::uint64_t>(
      reader.integer_or("step_cap", 4 * static_cast<std::int64_t>(scenario.graph.vertex_count()), 1,
                        std::numeric_limits<std::uint32_t>::max()));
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
  read_run_settings(reader, scenario);
  read_map_and_places(reader, resolve_map, scenario);
  read_segments(reader, scenario);
  read_planners(reader, registry, scenario);
  read_fusion(reader, scenario);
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
  if (key == "sensing_range") {
    (void)read_sensing_range(reader, node);
  } else if (key == "prior") {
    (void)read_prior(reader, node);
  } else if (key == "world") {
    (void)read_world(reader, node);
  } else if (key == "images") {
    (void)read_images(reader, node);
  } else {
    throw std::invalid_argument("check_override: '" + std::string(key) + "' cannot be overridden");
  }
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

} // namespace hazsim
