// `hazsim planners`: every registered planner (built-ins and `--plugin` libraries) with its
// declared parameters, as a scenario's `[[planners]]` table may set them, and its per-run metrics.

#include "commands.hpp"
#include "experiment_options.hpp"

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/session/planner_session.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <variant>

namespace hazsim::cli {
namespace {

struct PlannersOptions {
  PlannerSources sources;
  bool json = false;
};

nlohmann::ordered_json value_json(const ParameterValue& value) {
  return std::visit([](const auto& v) { return nlohmann::ordered_json(v); }, value);
}

nlohmann::ordered_json planners_json(const PlannerRegistry& registry) {
  nlohmann::ordered_json planners = nlohmann::ordered_json::array();
  for (const std::string& name : registry.names()) {
    const PlannerInfo& info = registry.info(name);
    nlohmann::ordered_json parameters = nlohmann::ordered_json::array();
    for (const ParameterSpec& spec : info.parameters) {
      parameters.push_back({{"name", spec.name},
                            {"type", parameter_type_name(spec.type)},
                            {"default", value_json(spec.default_value)},
                            {"range", spec.range_text()},
                            {"doc", spec.doc}});
    }
    nlohmann::ordered_json metrics = nlohmann::ordered_json::array();
    for (const MetricSpec& metric : info.metrics) {
      metrics.push_back({{"name", metric.name}, {"doc", metric.doc}});
    }
    planners.push_back(
        {{"name", name}, {"description", info.description}, {"parameters", parameters}, {"metrics", metrics}});
  }
  return planners;
}

void print_planners(const PlannerRegistry& registry) {
  for (const std::string& name : registry.names()) {
    const PlannerInfo& info = registry.info(name);
    fmt::print("{}\n  {}\n", name, info.description);
    if (info.parameters.empty()) {
      fmt::print("  (no parameters)\n");
    }
    for (const ParameterSpec& spec : info.parameters) {
      fmt::print("  {} = {}  ({}, {}): {}\n", spec.name, parameter_value_text(spec.default_value),
                 parameter_type_name(spec.type), spec.range_text(), spec.doc);
    }
    if (!info.metrics.empty()) {
      fmt::print("  per-run metrics (results.h5 runs/metrics/<cell>/<name>):\n");
    }
    for (const MetricSpec& metric : info.metrics) {
      fmt::print("    {}: {}\n", metric.name, metric.doc);
    }
  }
}

} // namespace

void add_planners_command(CLI::App& app) {
  auto options = std::make_shared<PlannersOptions>();
  auto* command = app.add_subcommand("planners", "List the registered planners, their parameters (name = default, "
                                                 "type, allowed values: what it does) and per-run metrics");
  add_planner_source_options(*command, options->sources);
  command->add_flag("--json", options->json, "print one JSON array instead");
  command->callback([options] {
    const PlannerSession session(options->sources);
    const PlannerRegistry& registry = session.registry();
    if (options->json) {
      fmt::print("{}\n", planners_json(registry).dump(1));
    } else {
      print_planners(registry);
    }
  });
}

} // namespace hazsim::cli
