// The `[[planners]]` of a scenario (checked against each planner's declared parameters, without
// making a planner) and the `baseline` they are compared with.

#include "scenario_sections.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/nearest_name.hpp"
#include "hazsim/scenario/baseline.hpp"
#include "hazsim/scenario/comparisons.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

namespace hazsim::scenario_sections {
namespace {

PlannerParameters::Value parameter_value(const TomlTableReader& reader, const toml::node& node, std::string_view key) {
  if (node.is_boolean()) {
    return node.as_boolean()->get();
  }
  if (node.is_integer()) {
    return node.as_integer()->get();
  }
  if (node.is_floating_point()) {
    return node.as_floating_point()->get();
  }
  if (node.is_string()) {
    return std::string(node.as_string()->get());
  }
  reader.fail(node, key, "a planner parameter must be a boolean, integer, float or string, not " + toml_type_name(node));
}

std::vector<Modality> read_modalities(TomlTableReader& reader, std::vector<int>& lines) {
  const toml::node& node = reader.require("modalities");
  const toml::array& list = reader.array(node, "modalities");
  std::vector<Modality> modalities;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = indexed_key("modalities", i);
    const std::string text = reader.text(list[i], key);
    const auto modality = parse_modality(text);
    if (!modality) {
      reader.fail(list[i], key, unknown_modality_message(text));
    }
    if (std::find(modalities.begin(), modalities.end(), *modality) != modalities.end()) {
      reader.fail(list[i], key, "modality '" + text + "' is listed twice");
    }
    modalities.push_back(*modality);
    lines.push_back(toml_line(list[i]));
  }
  return modalities;
}

PlannerSpec read_planner(TomlTableReader& reader, const PlannerRegistry& registry, const Graph& graph) {
  PlannerSpec spec;
  spec.line = reader.table_line();
  const toml::node& name = reader.require("name");
  spec.name = reader.text(name, "name");
  if (!registry.contains(spec.name)) {
    const std::vector<std::string> known = registry.names();
    reader.fail(name, "name", fmt::format("unknown planner '{}' (known: {}){}", spec.name, fmt::join(known, ", "),
                                          did_you_mean(spec.name, known)));
  }
  spec.file = reader.file();
  spec.label = reader.text_or("label", spec.name);
  spec.metrics = registry.info(spec.name).metrics;
  spec.modalities = read_modalities(reader, spec.modality_lines);
  // Every other key is one of the planner's parameters, unless it is no parameter of the planner
  // but a typo of a key every planner table has.
  static const std::vector<std::string> kTableKeys{"label", "modalities", "name"};
  const std::vector<ParameterSpec>& declared = registry.info(spec.name).parameters;
  PlannerParameters given;
  std::map<std::string, int> parameter_line;
  for (auto&& [key, node] : reader.table()) {
    const std::string k(key.str());
    if (k == "name" || k == "label" || k == "modalities") {
      continue;
    }
    const bool parameter = std::any_of(declared.begin(), declared.end(), [&](const ParameterSpec& p) { return p.name == k; });
    if (!parameter && nearest_name(k, kTableKeys)) {
      reader.fail_at(static_cast<int>(key.source().begin.line), k, "unknown key '" + k + "'" + did_you_mean(k, kTableKeys));
    }
    given.set(k, parameter_value(reader, node, k));
    parameter_line[k] = static_cast<int>(key.source().begin.line);
    reader.accept(k);
  }
  try {
    spec.parameters = registry.resolve(spec.name, given);
    registry.check_map(spec.name, graph, spec.parameters);
  } catch (const PlannerParameterError& error) {
    const auto line = parameter_line.find(error.key());
    reader.fail_at(line == parameter_line.end() ? spec.line : line->second, error.key(), error.what());
  }
  reader.finish();
  return spec;
}

} // namespace

void read_planners(TomlTableReader& root, const PlannerRegistry& registry, Scenario& scenario) {
  for (TomlTableReader& reader : root.tables(root.require("planners"), "planners")) {
    PlannerSpec spec = read_planner(reader, registry, scenario.graph);
    for (const PlannerSpec& other : scenario.planners) {
      if (other.label == spec.label) {
        reader.fail_at(spec.line, "label", "planner label '" + spec.label + "' is used twice (give one a different label)");
      }
    }
    scenario.planners.push_back(std::move(spec));
  }
  const auto labelled = [&](const std::string& label) {
    return std::any_of(scenario.planners.begin(), scenario.planners.end(),
                       [&](const PlannerSpec& p) { return p.label == label; });
  };
  if (const toml::node* baseline = root.get("baseline")) {
    scenario.baseline = root.text(*baseline, "baseline");
    if (!scenario.baseline.empty()) {
      if (const ResolvedCellReference resolved = resolve_cell_reference(scenario.planners, scenario.baseline);
          !resolved.reference) {
        root.fail(*baseline, "baseline", resolved.problem);
      }
    }
  } else if (labelled("shortest-path")) {
    scenario.baseline = "shortest-path";
  }
  if (const toml::node* compare = root.get("compare")) {
    const toml::array& entries = root.array(*compare, "compare");
    for (std::size_t i = 0; i < entries.size(); ++i) {
      scenario.comparisons.push_back(root.text(entries[i], indexed_key("compare", i)));
    }
    std::size_t index = 0;
    if (const std::string problem = comparisons_problem(scenario.planners, scenario.comparisons, index);
        !problem.empty()) {
      root.fail(entries[index], indexed_key("compare", index), problem);
    }
  }
}

} // namespace hazsim::scenario_sections
