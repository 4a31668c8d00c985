#pragma once
//! \file planner_parameters.hpp
//! A planner's parameters, declared by the planner itself (after OMPL's declared parameters): each
//! has a name, a type, a default, an allowed range or set of values, and one line of
//! documentation. A scenario's `[[planners]]` table gives values; they are checked against the
//! declaration — unknown keys, wrong types, values out of range — and completed with the defaults
//! before any planner is made, so a bad value is reported at its scenario line and `hazsim planners`
//! can list every parameter without constructing anything.

#include "hazsim/core/enum_text.hpp"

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

//! The allowed values of a numeric parameter: each end optional, inclusive or not.
struct ParameterRange {
  std::optional<ParameterSpec::Bound> minimum, maximum;

  static ParameterRange any() { return {}; }
  static ParameterRange at_least(double low) { return {ParameterSpec::Bound{low, true}, std::nullopt}; }
  //! [low, high]
  static ParameterRange closed(double low, double high) { return {ParameterSpec::Bound{low, true}, ParameterSpec::Bound{high, true}}; }
  //! (low, high)
  static ParameterRange open(double low, double high) { return {ParameterSpec::Bound{low, false}, ParameterSpec::Bound{high, false}}; }
  //! [low, high)
  static ParameterRange closed_open(double low, double high) {
    return {ParameterSpec::Bound{low, true}, ParameterSpec::Bound{high, false}};
  }
};

//! A parameter declared for several planners alike (its name, range and doc), each binding it to
//! its own Settings member.
struct SharedParameter {
  std::string name;
  ParameterRange range;
  std::string doc;
};

//! A planner's parameters, each declared once — its name, the member of the planner's Settings it
//! sets, its range or words, its one line of doc — after OMPL's declareParam. The declarations
//! (specs()) are what the registry lists and checks a scenario's values against, with the defaults
//! of `Settings{}`; settings() makes the planner's Settings from checked values; refusal() checks a
//! Settings made in code against the same declarations, so that the declaration is the only
//! range check there is.
template <class Settings> class ParameterSet {
public:
  ParameterSet& number(std::string name, double Settings::*field, ParameterRange range, std::string doc) {
    ParameterSpec spec = ParameterSpec::number(std::move(name), defaults_.*field, std::move(doc));
    return declare(ranged(std::move(spec), range), [field](Settings& s, const PlannerParameters& p, const std::string& key) {
      s.*field = p.number(key);
    }, [field](const Settings& s) { return ParameterValue(s.*field); });
  }
  ParameterSet& number(const SharedParameter& shared, double Settings::*field) {
    return number(shared.name, field, shared.range, shared.doc);
  }
  template <class Integer>
  ParameterSet& integer(std::string name, Integer Settings::*field, ParameterRange range, std::string doc) {
    ParameterSpec spec = ParameterSpec::integer(std::move(name), static_cast<std::int64_t>(defaults_.*field), std::move(doc));
    return declare(ranged(std::move(spec), range), [field](Settings& s, const PlannerParameters& p, const std::string& key) {
      s.*field = static_cast<Integer>(p.integer(key));
    }, [field](const Settings& s) { return ParameterValue(static_cast<std::int64_t>(s.*field)); });
  }
  ParameterSet& flag(std::string name, bool Settings::*field, std::string doc) {
    ParameterSpec spec = ParameterSpec::flag(std::move(name), defaults_.*field, std::move(doc));
    return declare(std::move(spec), [field](Settings& s, const PlannerParameters& p, const std::string& key) {
      s.*field = p.flag(key);
    }, [field](const Settings& s) { return ParameterValue(s.*field); });
  }
  //! A parameter whose text names a value of an enumeration (EnumText's words are its choices).
  template <class Enum>
  ParameterSet& choice(std::string name, Enum Settings::*field, const EnumText<Enum>& words, std::string doc) {
    std::vector<std::string> choices;
    for (std::string_view word : words.words()) {
      choices.emplace_back(word);
    }
    ParameterSpec spec =
        ParameterSpec::text(std::move(name), std::string(words.name(defaults_.*field)), std::move(choices), std::move(doc));
    return declare(std::move(spec), [field, words](Settings& s, const PlannerParameters& p, const std::string& key) {
      s.*field = *words.parse(p.text(key));
    }, [field, words](const Settings& s) { return ParameterValue(std::string(words.name(s.*field))); });
  }

  const std::vector<ParameterSpec>& specs() const { return specs_; }
  //! The Settings that checked values (resolve_parameters) give.
  Settings settings(const PlannerParameters& values) const {
    Settings settings = defaults_;
    for (std::size_t k = 0; k < specs_.size(); ++k) {
      setters_[k](settings, values, specs_[k].name);
    }
    return settings;
  }
  //! Why `settings` holds a value the declarations do not allow ("name: why"), or nothing.
  std::optional<std::string> refusal(const Settings& settings) const {
    for (std::size_t k = 0; k < specs_.size(); ++k) {
      if (const std::optional<std::string> why = specs_[k].refusal(getters_[k](settings))) {
        return specs_[k].name + ": " + *why;
      }
    }
    return std::nullopt;
  }
  //! std::invalid_argument naming `planner` when refusal() finds something.
  void require(const Settings& settings, std::string_view planner) const {
    if (const std::optional<std::string> why = refusal(settings)) {
      throw std::invalid_argument(std::string(planner) + ": " + *why);
    }
  }

private:
  using Setter = std::function<void(Settings&, const PlannerParameters&, const std::string&)>;
  using Getter = std::function<ParameterValue(const Settings&)>;

  static ParameterSpec ranged(ParameterSpec spec, const ParameterRange& range) {
    spec.minimum = range.minimum;
    spec.maximum = range.maximum;
    return spec;
  }
  ParameterSet& declare(ParameterSpec spec, Setter set, Getter get) {
    specs_.push_back(std::move(spec));
    setters_.push_back(std::move(set));
    getters_.push_back(std::move(get));
    return *this;
  }

  Settings defaults_{};
  std::vector<ParameterSpec> specs_;
  std::vector<Setter> setters_;
  std::vector<Getter> getters_;
};

} // namespace hazsim
