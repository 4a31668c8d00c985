#pragma once
//! \file scenario_keys.hpp
//! The top-level keys of a scenario file that set one value each (seed, runs, taus, world,
//! images, step_cap, speed, records, sensing_range, prior, python), each declared once: its name; how it
//! is read into a Scenario, with its checks (one line naming the file and the key); how the
//! resolved scenario records its value (results.h5's `@scenario_resolved`, and with it the sweep's
//! inputs key, so that no key can change results without changing the key); whether a family
//! variant may override it; and whether results.h5 also records it as a root attribute.
//! The sections ([map], [[segments]], [[planners]], [fusion]) and the place keys (start, exits)
//! have readers of their own (scenario_sections).

#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/scenario/scenario_source.hpp"

#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

struct ScenarioKey {
  std::string_view name;
  bool required = false;     //!< the scenario must give it
  bool overridable = false;  //!< a family's [[variants]] may set it
  bool after_map = false;    //!< read once the map is known (its default depends on it)
  bool recorded = false;     //!< results.h5 records it as `@<name>` too
  //! Reads `node` (null: the key is absent, keep or derive the default) into `scenario`.
  void (*read)(const TomlTableReader& reader, const toml::node* node, Scenario& scenario) = nullptr;
  //! Its value in the resolved scenario; null for a key recorded only by the scenario's text.
  nlohmann::ordered_json (*resolved)(const Scenario& scenario) = nullptr;
};

//! Every such key, in the order they are read and recorded.
std::span<const ScenarioKey> scenario_keys();
//! The key called `name`, if it is one.
const ScenarioKey* find_scenario_key(std::string_view name);
//! Sets document[name] to every key's resolved value that is not null (null: only in the text),
//! in the keys' order: the resolved scenario's one-value keys.
void add_resolved_keys(const Scenario& scenario, nlohmann::ordered_json& document);

//! The Python files of planners a scenario names (its key `python`), read before the scenario
//! itself, whose planners they may define; InputError naming the file and line for a bad entry.
std::vector<std::string> scenario_python_files(const ScenarioSource& source);

//! Reads the keys (those read after the map when `after_map`) from a scenario's root table.
void read_scenario_keys(TomlTableReader& reader, Scenario& scenario, bool after_map);

} // namespace hazsim
