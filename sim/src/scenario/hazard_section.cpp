#include "hazsim/hazard/hazard_spec.hpp"
#include "hazsim/core/danger.hpp"

#include "scenario_sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace hazsim::scenario_sections {
namespace {

double bounded_number(TomlTableReader& reader, std::string_view key, double fallback, double low, double high) {
  const toml::node* node = reader.get(key);
  if (!node) {
    return fallback;
  }
  const double value = reader.number(*node, key); // refuses NaN and infinities itself
  if (value < low || value > high) {
    reader.fail(*node, key, fmt::format("must be between {:g} and {:g}", low, high));
  }
  return value;
}

// The keys a part of the building may set: the [hazard] table's, or one [[hazard.segments]] table's.
// A level moves by at most 4 and a step's growth or spread of more than a few levels is no longer a
// model of anything, so the distributions are bounded at ±1000 (sd ≤ 1000): with z saturated at
// ±10¹² (linear_spread.hpp), no run can overflow.
LinearSpreadParameters read_parameters(TomlTableReader& reader, LinearSpreadParameters parameters) {
  constexpr double kBound = 1000;
  parameters.growth_mean = bounded_number(reader, "growth_mean", parameters.growth_mean, -kBound, kBound);
  parameters.growth_sd = bounded_number(reader, "growth_sd", parameters.growth_sd, 0, kBound);
  parameters.spread_mean = bounded_number(reader, "spread_mean", parameters.spread_mean, -kBound, kBound);
  parameters.spread_sd = bounded_number(reader, "spread_sd", parameters.spread_sd, 0, kBound);
  if (reader.get("initial")) {
    parameters.initial = static_cast<int>(reader.integer("initial", 1, kDangerLevels));
  }
  return parameters;
}

// The delay's parameters a part of the building may set: those of `delay` only (the others are
// unknown keys). `fallback` is what a part inherits; with `required`, a missing key is an error.
SpreadDelayParameters read_delay_parameters(TomlTableReader& reader, SpreadDelay delay, SpreadDelayParameters fallback,
                                            bool required) {
  const auto positive = [&](std::string_view key, double inherited) {
    const toml::node* node = required ? &reader.require(key) : reader.get(key);
    if (!node) {
      return inherited;
    }
    const double value = reader.number(*node, key);
    if (value <= 0) {
      reader.fail(*node, key, "must be a positive number");
    }
    return value;
  };
  switch (delay) {
  case SpreadDelay::exponential: fallback.rate = positive("rate", fallback.rate); break;
  case SpreadDelay::lognormal:
    fallback.median = positive("delay_median", fallback.median);
    fallback.sigma = positive("delay_sigma", fallback.sigma);
    break;
  case SpreadDelay::speed: fallback.speed = positive("spread_speed", fallback.speed); break;
  }
  return fallback;
}

// The [[hazard.segments]] tables: each names a segment once; `read` reads its parameters.
template <class Read> void read_segment_tables(TomlTableReader& hazard, const Scenario& scenario, HazardSpec& spec,
                                               Read read) {
  const toml::node* node = hazard.get("segments");
  if (!node) {
    return;
  }
  std::set<std::string> named;
  for (TomlTableReader& reader : hazard.tables(*node, "segments")) {
    const toml::node& name_node = reader.require("segment");
    const std::string name = reader.text(name_node, "segment");
    std::size_t index = 0;
    while (index < scenario.segments.size() && scenario.segments[index].name != name) {
      ++index;
    }
    if (index == scenario.segments.size()) {
      reader.fail(name_node, "segment", fmt::format("no [[segments]] table is named '{}'", name));
    }
    if (!named.insert(name).second) {
      reader.fail(name_node, "segment", fmt::format("segment '{}' has its hazard parameters set twice", name));
    }
    read(reader, index);
    spec.segment_names.push_back(name);
    reader.finish();
  }
}

void read_segment_parameters(TomlTableReader& hazard, const Scenario& scenario, HazardSpec& spec) {
  spec.segment.assign(scenario.segments.size(), spec.building);
  read_segment_tables(hazard, scenario, spec, [&](TomlTableReader& reader, std::size_t index) {
    spec.segment[index] = read_parameters(reader, spec.building);
  });
}

// `stages = [[seconds, level], …]`: from 0 on, times increasing, levels 1..5.
std::vector<std::pair<double, int>> read_stages(TomlTableReader& hazard, const toml::node& node) {
  std::vector<std::pair<double, int>> stages;
  for (const toml::node& entry : hazard.array(node, "stages")) {
    const toml::array* pair = entry.as_array();
    const auto* time = pair && pair->size() == 2 ? pair->get(0) : nullptr;
    const auto* level = pair && pair->size() == 2 ? pair->get(1) : nullptr;
    const std::optional<double> seconds = time ? time->value<double>() : std::nullopt;
    const std::optional<std::int64_t> value = level && level->is_integer() ? level->value<std::int64_t>() : std::nullopt;
    if (!seconds || !value || !std::isfinite(*seconds)) {
      hazard.fail(entry, "stages", "each stage is [seconds since ignition, level], e.g. [60, 4]");
    }
    if (*value < 1 || *value > kDangerLevels) {
      hazard.fail(entry, "stages", fmt::format("level {} is outside 1..5", *value));
    }
    if (stages.empty() ? *seconds != 0 : *seconds <= stages.back().first) {
      hazard.fail(entry, "stages", stages.empty() ? "the first stage starts at 0 s, the moment of ignition"
                                                  : "the stages' times must increase");
    }
    stages.emplace_back(*seconds, static_cast<int>(*value));
  }
  return stages;
}

void read_ignition_spread(TomlTableReader& hazard, const Scenario& scenario, HazardSpec& spec) {
  IgnitionSpreadSpec& ignition = spec.ignition;
  if (const toml::node* delay = hazard.get("delay")) {
    ignition.delay = hazard.choice(*delay, "delay", kSpreadDelayWords);
  }
  ignition.building = read_delay_parameters(hazard, ignition.delay, {}, true);
  if (const toml::node* stages = hazard.get("stages")) {
    ignition.stages = read_stages(hazard, *stages);
  }
  const toml::node* listed = hazard.get("ignitions");
  const toml::node* segment = hazard.get("ignition_segment");
  if ((listed == nullptr) == (segment == nullptr)) {
    hazard.fail_at(hazard.table_line(), listed ? "ignition_segment" : "ignitions",
                   "give either `ignitions` (the vertex ids that burn from time 0) or `ignition_segment` (a segment "
                   "whose `ignition_count` vertices, default 1, are drawn per run), not both nor neither");
  }
  if (listed) {
    ignition.ignitions =
        find_vertices(hazard, scenario.graph, *listed, "ignitions", read_vertex_ids(hazard, *listed, "ignitions"));
  } else {
    const std::string name = hazard.text(*segment, "ignition_segment");
    const auto found = std::find_if(scenario.segments.begin(), scenario.segments.end(),
                                    [&](const SegmentSpec& s) { return s.name == name; });
    if (found == scenario.segments.end()) {
      hazard.fail(*segment, "ignition_segment", fmt::format("no [[segments]] table is named '{}'", name));
    }
    ignition.ignition_segment = static_cast<std::uint32_t>(found - scenario.segments.begin());
    ignition.ignition_segment_name = name;
    ignition.ignition_count = static_cast<std::uint32_t>(
        hazard.integer_or("ignition_count", 1, 1, static_cast<std::int64_t>(found->vertices.size())));
  }
  ignition.segment.assign(scenario.segments.size(), ignition.building);
  read_segment_tables(hazard, scenario, spec, [&](TomlTableReader& reader, std::size_t index) {
    ignition.segment[index] = read_delay_parameters(reader, ignition.delay, ignition.building, false);
  });
}

// One vertex id at `key`, found in the map.
VertexIndex read_one_vertex(TomlTableReader& reader, const Graph& graph, const toml::node& node, std::string_view key) {
  const std::string id = reader.vertex_id(node, key);
  return find_vertices(reader, graph, node, key, {id}).front();
}

// `[[hazard.closures]]`: what closes (exactly one of `vertex`, `exit`, `link`), when (exactly one of
// `at` and `level`), and whether the team is told (`told`).
ClosureSpec read_closure(TomlTableReader& reader, const Graph& graph) {
  ClosureSpec closure;
  closure.line = reader.table_line();
  const toml::node* vertex = reader.get("vertex");
  const toml::node* exit = reader.get("exit");
  const toml::node* link = reader.get("link");
  if ((vertex != nullptr) + (exit != nullptr) + (link != nullptr) != 1) {
    reader.fail_at(closure.line, "vertex",
                   "give exactly one of `vertex` (an id), `exit` (an exit's id) or `link` (a pair of ids)");
  }
  if (vertex) {
    closure.vertex = read_one_vertex(reader, graph, *vertex, "vertex");
    closure.name = "vertex " + graph.vertex(closure.vertex).id;
  } else if (exit) {
    closure.target = ClosureTarget::exit;
    closure.vertex = read_one_vertex(reader, graph, *exit, "exit");
    if (!graph.is_exit(closure.vertex)) {
      reader.fail(*exit, "exit", fmt::format("vertex '{}' is not an exit", graph.vertex(closure.vertex).id));
    }
    closure.name = "exit " + graph.vertex(closure.vertex).id;
  } else {
    closure.target = ClosureTarget::link;
    const toml::array& ends = reader.array(*link, "link");
    if (ends.size() != 2) {
      reader.fail(*link, "link", "a link is a pair of vertex ids, e.g. [\"16\", \"17\"]");
    }
    closure.vertex = read_one_vertex(reader, graph, *ends.get(0), "link");
    closure.other = read_one_vertex(reader, graph, *ends.get(1), "link");
    if (!graph.find_arc(closure.vertex, closure.other) && !graph.find_arc(closure.other, closure.vertex)) {
      reader.fail(*link, "link", fmt::format("no link joins '{}' and '{}'", graph.vertex(closure.vertex).id,
                                             graph.vertex(closure.other).id));
    }
    closure.name = fmt::format("link {}–{}", graph.vertex(closure.vertex).id, graph.vertex(closure.other).id);
  }
  const toml::node* at = reader.get("at");
  const toml::node* level = reader.get("level");
  if ((at == nullptr) == (level == nullptr)) {
    reader.fail_at(closure.line, at ? "level" : "at",
                   "give either `at` (the closing time in seconds) or `level` (the hazard level that closes it), "
                   "not both nor neither");
  }
  if (at) {
    closure.at = reader.number(*at, "at");
    if (*closure.at < 0) {
      reader.fail(*at, "at", "must be a time ≥ 0 seconds");
    }
  } else {
    closure.level = static_cast<int>(reader.integer("level", 1, kDangerLevels));
  }
  if (const toml::node* told = reader.get("told")) {
    closure.told = reader.flag(*told, "told");
  }
  reader.finish();
  return closure;
}

void read_closures(TomlTableReader& hazard, const Scenario& scenario, HazardSpec& spec) {
  if (const toml::node* node = hazard.get("closures")) {
    for (TomlTableReader& reader : hazard.tables(*node, "closures")) {
      spec.closures.push_back(read_closure(reader, scenario.graph));
    }
  }
}

} // namespace

void read_hazard(TomlTableReader& root, Scenario& scenario) {
  const toml::node* node = root.get("hazard");
  if (!node) {
    return;
  }
  TomlTableReader hazard(root.subtable(*node, "hazard"), "hazard", root.file());
  HazardSpec spec;
  spec.line = hazard.table_line();
  if (const toml::node* model = hazard.get("model")) {
    spec.model = hazard.choice(*model, "model", kHazardModelWords);
    spec.line = toml_line(*model);
  }
  if (spec.model == HazardModel::linear_spread) {
    const toml::node& step = hazard.require("step");
    spec.step = hazard.number(step, "step");
    spec.step_line = toml_line(step);
    if (!std::isfinite(spec.step) || spec.step <= 0) {
      hazard.fail(step, "step", "must be a positive number of seconds");
    }
    if (const toml::node* kind = hazard.get("kind")) {
      spec.kind = hazard.choice(*kind, "kind", kHazardKindWords);
    }
    spec.building = read_parameters(hazard, linear_spread_preset(spec.kind));
    read_segment_parameters(hazard, scenario, spec);
  } else if (spec.model == HazardModel::ignition_spread) {
    read_ignition_spread(hazard, scenario, spec);
  }
  read_closures(hazard, scenario, spec);
  if (const toml::node* known = hazard.get("known")) {
    spec.known = hazard.flag(*known, "known");
  }
  hazard.finish(); // with model = "static", any other key is unknown
  scenario.hazard = std::move(spec);
}

} // namespace hazsim::scenario_sections
