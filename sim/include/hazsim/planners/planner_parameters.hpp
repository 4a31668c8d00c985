#pragma once
//! \file planner_parameters.hpp
//! A planner's parameters, declared by the planner itself (after OMPL's declared parameters): each
//! has a name, a type, a default, an allowed range or set of values, and one line of
//! documentation. A scenario's `[[planners]]` table gives values; they are checked against the
//! declaration — unknown keys, wrong types, values out of range — and completed with the defaults
//! before any planner is made, so a bad value is reported at its scenario line and `hazsim planners`
//! can list every parameter without constructing anything.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hazsim {

//! A parameter the planner cannot accept: `key` names it so that the scenario reader can point at
//! its line.
class PlannerParameterError : public std::runtime_error {
public:
  PlannerParameterError(std::string key, const std::string& problem)
      : std::runtime_error(problem), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

private:
  std::string key_;
};

enum class ParameterType { number, integer, flag, text };

//! "number", "integer", "flag", "text".
std::string_view parameter_type_name(ParameterType type);

//! A parameter's value as TOML gives it.
using ParameterValue = std::variant<bool, std::int64_t, double, std::string>;

//! The declaration of one parameter.
struct ParameterSpec {
  //! One end of a numeric range.
  struct Bound {
    double value = 0;
    bool inclusive = true;
  };

  std::string name;
  ParameterType type = ParameterType::number;
  ParameterValue default_value;
  std::optional<Bound> minimum; //!< number and integer only
  std::optional<Bound> maximum;
  std::vector<std::string> choices; //!< text only: the allowed values (empty: any text)
  std::string doc;                  //!< one line

  static ParameterSpec number(std::string name, double fallback, std::string doc);
  static ParameterSpec integer(std::string name, std::int64_t fallback, std::string doc);
  static ParameterSpec flag(std::string name, bool fallback, std::string doc);
  static ParameterSpec text(std::string name, std::string fallback, std::vector<std::string> choices, std::string doc);

  //! Range setters, for declarations written in one expression.
  ParameterSpec& at_least(double value) { return set(minimum, value, true); }
  ParameterSpec& greater_than(double value) { return set(minimum, value, false); }
  ParameterSpec& at_most(double value) { return set(maximum, value, true); }
  ParameterSpec& less_than(double value) { return set(maximum, value, false); }

  //! The allowed values in words: "(0, 1)", "[0, 1000]", "\"hops\" or \"length\"", "any".
  std::string range_text() const;
  //! Why `value` is not allowed (type, range, choices), or nothing when it is.
  std::optional<std::string> refusal(const ParameterValue& value) const;

private:
  ParameterSpec& set(std::optional<Bound>& end, double value, bool inclusive) {
    end = Bound{value, inclusive};
    return *this;
  }
};

//! A value as a scenario would write it: 1e-06, 3, true, "hops".
std::string parameter_value_text(const ParameterValue& value);

//! A planner's parameter values by name.
class PlannerParameters {
public:
  using Value = ParameterValue;

  void set(std::string key, Value value) { values_[std::move(key)] = std::move(value); }
  bool contains(std::string_view key) const { return values_.find(key) != values_.end(); }

  //! Typed access to a value that resolve_parameters has checked (an integer reads as a number).
  //! A key that is missing or of another type is a PlannerParameterError: the declaration and the
  //! factory disagree.
  double number(std::string_view key) const;
  std::int64_t integer(std::string_view key) const;
  bool flag(std::string_view key) const;
  const std::string& text(std::string_view key) const;

  //! Every key and its value as text (for the results' record of the scenario).
  std::map<std::string, std::string, std::less<>> as_text() const;
  const std::map<std::string, Value, std::less<>>& values() const { return values_; }

private:
  const Value& at(std::string_view key) const;
  std::map<std::string, Value, std::less<>> values_;
};

//! Checks `given` against the declarations of planner `planner` and fills in every default:
//! PlannerParameterError naming the key for an unknown key, a wrong type or a value out of range.
PlannerParameters resolve_parameters(std::span<const ParameterSpec> declared, const PlannerParameters& given,
                                     std::string_view planner);

} // namespace hazsim
