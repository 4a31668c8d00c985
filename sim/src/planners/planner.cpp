#include "hazsim/planners/planner.hpp"

#include "hazsim/planners/risk_aware_planner.hpp"
#include "hazsim/planners/shortest_path_planner.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace hazsim {

const PlannerParameters::Entry* PlannerParameters::find(std::string_view key) const {
  const auto found = values_.find(key);
  if (found == values_.end()) {
    return nullptr;
  }
  found->second.used = true;
  return &found->second;
}

double PlannerParameters::number(std::string_view key, double fallback) const {
  const Entry* entry = find(key);
  if (!entry) {
    return fallback;
  }
  if (const auto* value = std::get_if<double>(&entry->value)) {
    return *value;
  }
  if (const auto* value = std::get_if<std::int64_t>(&entry->value)) {
    return static_cast<double>(*value);
  }
  throw PlannerParameterError(std::string(key), "must be a number");
}

std::int64_t PlannerParameters::integer(std::string_view key, std::int64_t fallback) const {
  const Entry* entry = find(key);
  if (!entry) {
    return fallback;
  }
  if (const auto* value = std::get_if<std::int64_t>(&entry->value)) {
    return *value;
  }
  throw PlannerParameterError(std::string(key), "must be an integer");
}

bool PlannerParameters::flag(std::string_view key, bool fallback) const {
  const Entry* entry = find(key);
  if (!entry) {
    return fallback;
  }
  if (const auto* value = std::get_if<bool>(&entry->value)) {
    return *value;
  }
  throw PlannerParameterError(std::string(key), "must be true or false");
}

std::string PlannerParameters::text(std::string_view key, std::string fallback) const {
  const Entry* entry = find(key);
  if (!entry) {
    return fallback;
  }
  if (const auto* value = std::get_if<std::string>(&entry->value)) {
    return *value;
  }
  throw PlannerParameterError(std::string(key), "must be a string");
}

std::vector<std::string> PlannerParameters::unused() const {
  std::vector<std::string> keys;
  for (const auto& [key, entry] : values_) {
    if (!entry.used) {
      keys.push_back(key);
    }
  }
  return keys;
}

std::map<std::string, std::string, std::less<>> PlannerParameters::as_text() const {
  std::map<std::string, std::string, std::less<>> text;
  for (const auto& [key, entry] : values_) {
    text[key] = std::visit(
        [](const auto& value) -> std::string {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, bool>) {
            return value ? "true" : "false";
          } else if constexpr (std::is_same_v<T, std::string>) {
            return value;
          } else {
            return fmt::format("{}", value);
          }
        },
        entry.value);
  }
  return text;
}

PlannerRegistry PlannerRegistry::with_builtins() {
  PlannerRegistry registry;
  register_risk_aware_planner(registry);
  register_shortest_path_planner(registry);
  return registry;
}

void PlannerRegistry::add(std::string name, std::string description, PlannerFactory factory) {
  if (name.empty() || !factory) {
    throw std::invalid_argument("a planner needs a name and a factory");
  }
  if (contains(name)) {
    throw std::invalid_argument("a planner named '" + name + "' is already registered");
  }
  entries_.emplace(std::move(name), Entry{std::move(description), std::move(factory)});
}

std::vector<std::string> PlannerRegistry::names() const {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries_) {
    names.push_back(name);
  }
  return names;
}

const std::string& PlannerRegistry::description(std::string_view name) const {
  return entries_.at(std::string(name)).description;
}

std::unique_ptr<Planner> PlannerRegistry::create(std::string_view name, const PlannerParameters& parameters) const {
  const auto found = entries_.find(name);
  if (found == entries_.end()) {
    throw std::invalid_argument("no planner named '" + std::string(name) + "'");
  }
  const PlannerParameters copy = parameters;
  copy.forget_reads();
  std::unique_ptr<Planner> planner = found->second.factory(copy);
  if (const auto unused = copy.unused(); !unused.empty()) {
    throw PlannerParameterError(unused.front(), "unknown parameter of planner '" + std::string(name) + "'");
  }
  if (!planner) {
    throw std::invalid_argument("the factory of planner '" + std::string(name) + "' returned nothing");
  }
  return planner;
}

} // namespace hazsim
