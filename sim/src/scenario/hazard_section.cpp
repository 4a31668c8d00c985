#include "hazsim/hazard/hazard_spec.hpp"
#include "hazsim/core/danger.hpp"

#include "scenario_sections.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <set>

namespace hazsim::scenario_sections {
namespace {

double finite_number(TomlTableReader& reader, std::string_view key, double fallback, double low) {
  const toml::node* node = reader.get(key);
  if (!node) {
    return fallback;
  }
  const double value = reader.number(*node, key); // refuses NaN and infinities itself
  if (value < low) {
    reader.fail(*node, key, "must be ≥ 0");
  }
  return value;
}

// The keys a part of the building may set: the [hazard] table's, or one [[hazard.segments]] table's.
LinearSpreadParameters read_parameters(TomlTableReader& reader, LinearSpreadParameters parameters) {
  constexpr double kAny = -std::numeric_limits<double>::infinity();
  parameters.growth_mean = finite_number(reader, "growth_mean", parameters.growth_mean, kAny);
  parameters.growth_sd = finite_number(reader, "growth_sd", parameters.growth_sd, 0);
  parameters.spread_mean = finite_number(reader, "spread_mean", parameters.spread_mean, kAny);
  parameters.spread_sd = finite_number(reader, "spread_sd", parameters.spread_sd, 0);
  if (reader.get("initial")) {
    parameters.initial = static_cast<int>(reader.integer("initial", 1, kDangerLevels));
  }
  return parameters;
}

void read_segment_parameters(TomlTableReader& hazard, const Scenario& scenario, HazardSpec& spec) {
  spec.segment.assign(scenario.segments.size(), spec.building);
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
    spec.segment[index] = read_parameters(reader, spec.building);
    spec.segment_names.push_back(name);
    reader.finish();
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
  }
  hazard.finish(); // with model = "static", any other key is unknown
  scenario.hazard = std::move(spec);
}

} // namespace hazsim::scenario_sections
