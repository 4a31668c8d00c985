#include "hazsim/planners/planner_registry.hpp"

#include "hazsim/planners/forecast_planner.hpp"
#include "hazsim/planners/hindsight_planner.hpp"
#include "hazsim/planners/optimal_planner.hpp"
#include "hazsim/planners/pomcp_planner.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/planners/shortest_path_planner.hpp"
#include "hazsim/planners/spatial_planner.hpp"

#include <set>
#include <stdexcept>

namespace hazsim {

PlannerRegistry PlannerRegistry::with_builtins() {
  PlannerRegistry registry;
  register_risk_aware_planner(registry);
  register_shortest_path_planner(registry);
  register_hindsight_planner(registry);
  register_spatial_planner(registry);
  register_pomcp_planner(registry);
  register_forecast_planner(registry);
  register_optimal_planner(registry);
  return registry;
}

void PlannerRegistry::add(std::string name, std::string description, std::vector<ParameterSpec> parameters,
                          PlannerFactory factory, PlannerMapCheck map_check, std::vector<MetricSpec> metrics) {
  if (name.empty() || !factory) {
    throw std::invalid_argument("a planner needs a name and a factory");
  }
  if (contains(name)) {
    throw std::invalid_argument("a planner named '" + name + "' is already registered");
  }
  std::set<std::string> seen;
  for (const ParameterSpec& spec : parameters) {
    if (spec.name.empty() || !seen.insert(spec.name).second) {
      throw std::invalid_argument("planner '" + name + "' declares parameter '" + spec.name + "' twice or unnamed");
    }
    if (const auto problem = spec.refusal(spec.default_value)) {
      throw std::invalid_argument("planner '" + name + "': the default of '" + spec.name + "' " + *problem);
    }
  }
  std::set<std::string> metric_names;
  for (const MetricSpec& metric : metrics) {
    if (const auto problem = metric_name_refusal(metric.name)) {
      throw std::invalid_argument("planner '" + name + "': metric name '" + metric.name + "' " + *problem);
    }
    if (!metric_names.insert(metric.name).second) {
      throw std::invalid_argument("planner '" + name + "' declares metric '" + metric.name + "' twice");
    }
  }
  PlannerInfo info{name,          std::move(description), std::move(parameters), std::move(factory),
                   std::move(map_check), std::move(metrics)};
  entries_.emplace(std::move(name), std::move(info));
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries_) {
    names.push_back(name);
  }
  return names;
}

const PlannerInfo& PlannerRegistry::info(std::string_view name) const {
  const auto found = entries_.find(name);
  if (found == entries_.end()) {
    throw std::out_of_range("no planner named '" + std::string(name) + "'");
  }
  return found->second;
}

PlannerParameters PlannerRegistry::resolve(std::string_view name, const PlannerParameters& given) const {
  return resolve_parameters(info(name).parameters, given, name);
}

void PlannerRegistry::check_map(std::string_view name, const Graph& graph, const PlannerParameters& resolved) const {
  if (const PlannerInfo& planner = info(name); planner.map_check) {
    planner.map_check(graph, resolved);
  }
}

std::unique_ptr<Planner> PlannerRegistry::create(std::string_view name, const PlannerParameters& parameters) const {
  const PlannerInfo& planner = info(name);
  std::unique_ptr<Planner> made = planner.factory(resolve_parameters(planner.parameters, parameters, name));
  if (!made) {
    throw std::invalid_argument("the factory of planner '" + std::string(name) + "' returned nothing");
  }
  return made;
}

} // namespace hazsim
