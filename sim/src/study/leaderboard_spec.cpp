// Reading a leaderboard file (study/leaderboard.hpp).

#include "hazsim/study/leaderboard.hpp"

#include "hazsim/io/text_file.hpp"
#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/scenario/scenario_source.hpp"
#include "hazsim/sensing/modality.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

// A set's path, relative to the file that wrote it: a set inherited through `extends` keeps its
// base file's directory (toml++ keeps each node's file through the merge).
fs::path relative_to(const toml::node& node, const fs::path& file, const std::string& text) {
  const fs::path path(text);
  if (path.is_absolute()) {
    return path;
  }
  const fs::path origin = node.source().path ? fs::path(*node.source().path) : file;
  return (origin.parent_path() / path).lexically_normal();
}

std::vector<std::string> read_modalities(TomlTableReader& reader, const toml::node& node, const std::string& key) {
  const toml::array& list = reader.array(node, key);
  std::vector<std::string> modalities;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string item = indexed_key(key, i);
    std::string text = reader.text(list[i], item);
    if (!parse_modality(text)) {
      reader.fail(list[i], item, unknown_modality_message(text));
    }
    modalities.push_back(std::move(text));
  }
  return modalities;
}

std::vector<LeaderboardSet> read_sets(TomlTableReader& root) {
  std::vector<LeaderboardSet> sets;
  std::set<std::string> names;
  for (TomlTableReader& reader : root.tables(root.require("sets"), "sets")) {
    LeaderboardSet set;
    set.line = reader.table_line();
    set.name = unique_plain_name(reader, names, "set", "it names a directory");
    const toml::node* scenario = reader.get("scenario");
    const toml::node* family = reader.get("family");
    const toml::node* directory = reader.get("directory");
    if ((scenario != nullptr) + (family != nullptr) + (directory != nullptr) != 1) {
      reader.fail_at(set.line, "", "a set names one of a `scenario`, a `family` or a `directory` of scenarios");
    }
    if (scenario) {
      set.scenario = relative_to(*scenario, root.file(), reader.text(*scenario, "scenario"));
    } else {
      if (family) {
        set.family = relative_to(*family, root.file(), reader.text(*family, "family"));
      } else {
        set.directory = relative_to(*directory, root.file(), reader.text(*directory, "directory"));
        if (!fs::is_directory(set.directory)) {
          reader.fail(*directory, "directory", fmt::format("'{}' is not a directory", set.directory.string()));
        }
      }
      if (const toml::node* count = reader.get("count")) {
        set.count = static_cast<std::uint32_t>(reader.integer(*count, "count", 1, kMaxFamilyScenarios));
      }
    }
    if (const toml::node* modalities = reader.get("modalities")) {
      set.modalities = read_modalities(reader, *modalities, "modalities");
    }
    if (const toml::node* states = reader.get("solve_max_states")) {
      set.solve_max_states = static_cast<std::uint64_t>(reader.integer(*states, "solve_max_states", 1, 1'000'000'000));
    }
    reader.finish();
    sets.push_back(std::move(set));
  }
  return sets;
}

} // namespace

bool is_leaderboard(const toml::table& root) { return root.contains("sets"); }

LeaderboardSpec parse_leaderboard(const std::string& text, const fs::path& file) {
  return parse_leaderboard_table(parse_toml(text, file), file, text);
}

LeaderboardSpec parse_leaderboard_table(const toml::table& root, const fs::path& file, const std::string& text) {
  TomlTableReader reader(root, "", file);
  LeaderboardSpec spec;
  static_cast<StudyFileHeader&>(spec) = read_study_file_header(reader, file, text);
  spec.runs = static_cast<std::uint64_t>(reader.integer_or("runs", 200, 1, 1'000'000'000));
  if (const toml::node* taus = reader.get("taus")) {
    spec.taus.clear();
    const toml::array& list = reader.array(*taus, "taus");
    for (std::size_t i = 0; i < list.size(); ++i) {
      spec.taus.push_back(static_cast<int>(reader.integer(list[i], indexed_key("taus", i), 1, kDangerLevels)));
    }
  }
  spec.modalities = read_modalities(reader, reader.require("modalities"), "modalities");
  spec.baseline = reader.text_or("baseline", spec.baseline);
  spec.reference = reader.text_or("reference", spec.reference);
  spec.timing_runs = static_cast<std::uint64_t>(reader.integer_or("timing_runs", 20, 0, 1'000'000));
  spec.sets = read_sets(reader);
  const toml::node& planners = reader.require("planners");
  const toml::array& list = reader.array(planners, "planners");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const toml::table* table = list[i].as_table();
    if (!table) {
      reader.fail(list[i], indexed_key("planners", i), "must be a table ([[planners]])");
    }
    toml::table planner = *table;
    const toml::node* label = planner.get("label");
    const toml::node* name = planner.get("name");
    if (!name || !name->is_string() || (label && !label->is_string())) {
      reader.fail(list[i], indexed_key("planners", i), "a planner needs a string `name` (and a string `label`, if any)");
    }
    labels.insert(std::string(label ? label->as_string()->get() : name->as_string()->get()));
    spec.planners.push_back(std::move(planner)); // checked against the registry in every scenario
  }
  for (const auto& [key, label] : {std::pair{"baseline", spec.baseline}, std::pair{"reference", spec.reference}}) {
    if (!labels.count(label)) {
      reader.fail(*reader.get("planners"), key,
                  fmt::format("the {} '{}' is not the label of one of the [[planners]]", key, label));
    }
  }
  reader.finish();
  return spec;
}

LeaderboardSpec load_leaderboard(const fs::path& file) {
  const ScenarioSource source = read_scenario_source(file); // its extends resolved, as a scenario's
  return parse_leaderboard_table(source.table, file, source.text);
}

std::optional<LeaderboardSpec> load_leaderboard_if_one(const fs::path& file) {
  const ScenarioSource source = read_scenario_source(file); // read and resolved once
  if (!is_leaderboard(source.table)) {
    return std::nullopt;
  }
  return parse_leaderboard_table(source.table, file, source.text);
}

const std::vector<std::string>& LeaderboardSpec::modalities_of(const LeaderboardSet& set) const {
  return set.modalities.empty() ? modalities : set.modalities;
}

toml::array LeaderboardSpec::planners_of(const LeaderboardSet& set) const {
  toml::array tables;
  for (const toml::node& node : planners) {
    toml::table planner = *node.as_table();
    if (!planner.contains("modalities")) {
      toml::array list;
      for (const std::string& modality : modalities_of(set)) {
        list.push_back(modality);
      }
      planner.insert("modalities", std::move(list));
    }
    tables.push_back(std::move(planner));
  }
  return tables;
}

} // namespace hazsim
