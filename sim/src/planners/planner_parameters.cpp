#include "hazsim/planners/planner_parameters.hpp"

#include "hazsim/core/nearest_name.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace hazsim {

std::string_view parameter_type_name(ParameterType type) {
  switch (type) {
  case ParameterType::number: return "number";
  case ParameterType::integer: return "integer";
  case ParameterType::flag: return "flag";
  case ParameterType::text: return "text";
  }
  return "?";
}

ParameterSpec ParameterSpec::number(std::string name, double fallback, std::string doc) {
  return ParameterSpec{std::move(name), ParameterType::number, fallback, {}, {}, {}, std::move(doc)};
}

ParameterSpec ParameterSpec::integer(std::string name, std::int64_t fallback, std::string doc) {
  return ParameterSpec{std::move(name), ParameterType::integer, fallback, {}, {}, {}, std::move(doc)};
}

ParameterSpec ParameterSpec::flag(std::string name, bool fallback, std::string doc) {
  return ParameterSpec{std::move(name), ParameterType::flag, fallback, {}, {}, {}, std::move(doc)};
}

ParameterSpec ParameterSpec::text(std::string name, std::string fallback, std::vector<std::string> choices,
                                  std::string doc) {
  return ParameterSpec{std::move(name), ParameterType::text, std::move(fallback), {}, {}, std::move(choices),
                       std::move(doc)};
}

std::string parameter_value_text(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "\"" + v + "\"";
        } else {
          return fmt::format("{}", v);
        }
      },
      value);
}

std::string ParameterSpec::range_text() const {
  if (type == ParameterType::flag) {
    return "true or false";
  }
  if (type == ParameterType::text) {
    if (choices.empty()) {
      return "any text";
    }
    std::vector<std::string> quoted;
    for (const std::string& choice : choices) {
      quoted.push_back("\"" + choice + "\"");
    }
    return fmt::format("{}", fmt::join(quoted, " or "));
  }
  if (!minimum && !maximum) {
    return "any";
  }
  if (type == ParameterType::integer && (!minimum || minimum->inclusive) && (!maximum || maximum->inclusive)) {
    return fmt::format("{}..{}", minimum ? fmt::format("{}", minimum->value) : "",
                       maximum ? fmt::format("{}", maximum->value) : "");
  }
  return fmt::format("{}{}, {}{}", minimum && minimum->inclusive ? "[" : "(",
                     minimum ? fmt::format("{}", minimum->value) : "−∞", maximum ? fmt::format("{}", maximum->value) : "∞",
                     maximum && maximum->inclusive ? "]" : ")");
}

std::optional<std::string> ParameterSpec::refusal(const ParameterValue& value) const {
  switch (type) {
  case ParameterType::flag:
    return std::holds_alternative<bool>(value) ? std::nullopt : std::optional<std::string>("must be true or false");
  case ParameterType::text: {
    const auto* text = std::get_if<std::string>(&value);
    if (!text) {
      return "must be a string";
    }
    if (!choices.empty() && std::find(choices.begin(), choices.end(), *text) == choices.end()) {
      return fmt::format("must be {}, not \"{}\"", range_text(), *text);
    }
    return std::nullopt;
  }
  case ParameterType::integer:
  case ParameterType::number: break;
  }
  double number = 0;
  if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    number = static_cast<double>(*integer);
  } else if (const auto* real = std::get_if<double>(&value); real && type == ParameterType::number) {
    number = *real;
  } else {
    return type == ParameterType::integer ? "must be an integer" : "must be a number";
  }
  if (!std::isfinite(number)) {
    return "must be finite";
  }
  const bool low_ok = !minimum || (minimum->inclusive ? number >= minimum->value : number > minimum->value);
  const bool high_ok = !maximum || (maximum->inclusive ? number <= maximum->value : number < maximum->value);
  if (!low_ok || !high_ok) {
    return fmt::format("must lie in {}, not {}", range_text(), parameter_value_text(value));
  }
  return std::nullopt;
}

const PlannerParameters::Value& PlannerParameters::at(std::string_view key) const {
  const auto found = values_.find(key);
  if (found == values_.end()) {
    throw PlannerParameterError(std::string(key), "the planner reads an undeclared parameter '" + std::string(key) + "'");
  }
  return found->second;
}

double PlannerParameters::number(std::string_view key) const {
  const Value& value = at(key);
  if (const auto* real = std::get_if<double>(&value)) {
    return *real;
  }
  if (const auto* integer = std::get_if<std::int64_t>(&value)) {
    return static_cast<double>(*integer);
  }
  throw PlannerParameterError(std::string(key), "must be a number");
}

std::int64_t PlannerParameters::integer(std::string_view key) const {
  if (const auto* integer = std::get_if<std::int64_t>(&at(key))) {
    return *integer;
  }
  throw PlannerParameterError(std::string(key), "must be an integer");
}

bool PlannerParameters::flag(std::string_view key) const {
  if (const auto* flag = std::get_if<bool>(&at(key))) {
    return *flag;
  }
  throw PlannerParameterError(std::string(key), "must be true or false");
}

const std::string& PlannerParameters::text(std::string_view key) const {
  if (const auto* text = std::get_if<std::string>(&at(key))) {
    return *text;
  }
  throw PlannerParameterError(std::string(key), "must be a string");
}

std::map<std::string, std::string, std::less<>> PlannerParameters::as_text() const {
  std::map<std::string, std::string, std::less<>> text;
  for (const auto& [key, value] : values_) {
    const auto* string = std::get_if<std::string>(&value);
    text[key] = string ? *string : parameter_value_text(value);
  }
  return text;
}

PlannerParameters resolve_parameters(std::span<const ParameterSpec> declared, const PlannerParameters& given,
                                     std::string_view planner) {
  for (const auto& entry : given.values()) {
    const std::string& key = entry.first; // a named reference: a lambda may not capture a structured binding (clang)
    const bool known = std::any_of(declared.begin(), declared.end(), [&](const ParameterSpec& s) { return s.name == key; });
    if (!known) {
      std::vector<std::string> names;
      for (const ParameterSpec& spec : declared) {
        names.push_back(spec.name);
      }
      throw PlannerParameterError(key, fmt::format("unknown parameter of planner '{}' ({}){}", planner,
                                                   names.empty() ? std::string("it has none")
                                                                 : fmt::format("its parameters: {}", fmt::join(names, ", ")),
                                                   did_you_mean(key, names)));
    }
  }
  PlannerParameters resolved;
  for (const ParameterSpec& spec : declared) {
    if (!given.contains(spec.name)) {
      resolved.set(spec.name, spec.default_value);
      continue;
    }
    const ParameterValue& value = given.values().find(spec.name)->second;
    if (const auto problem = spec.refusal(value)) {
      throw PlannerParameterError(spec.name, *problem);
    }
    // A number given as a TOML integer is stored as the number it is.
    const auto* integer = std::get_if<std::int64_t>(&value);
    resolved.set(spec.name, spec.type == ParameterType::number && integer ? ParameterValue(static_cast<double>(*integer))
                                                                          : value);
  }
  return resolved;
}

} // namespace hazsim
