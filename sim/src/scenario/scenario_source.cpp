#include "hazsim/scenario/scenario_source.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/nearest_name.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/scenario/map_path.hpp"

#include <fmt/format.h>

#include <optional>
#include <sstream>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kExtends = "extends";
constexpr std::string_view kAddPlanners = "add_planners";

// Every key of `base` that `over` lacks is moved into `over`; a table both have merges the same
// way one level down. Moved, never copied: a toml++ copy drops the node's file and line.
void merge_under(toml::table& over, toml::table& base) {
  for (auto&& [key, node] : base) {
    toml::node* mine = over.get(key.str());
    if (!mine) {
      over.insert(key, std::move(node));
    } else if (mine->is_table() && node.is_table()) {
      merge_under(*mine->as_table(), *node.as_table());
    }
  }
}

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code error;
  return fs::weakly_canonical(a, error) == fs::weakly_canonical(b, error);
}

// The table of `file` (content `text`) with its bases merged under it; `chain` collects the files
// read, this one first, and their SHA-256.
toml::table resolve(const std::string& text, const fs::path& file, std::vector<fs::path>& chain,
                    std::vector<std::string>& digests) {
  toml::table own = parse_toml(text, file);
  chain.push_back(file);
  digests.push_back(sha256_bytes(text));
  const TomlTableReader reader(own, "", file); // for messages only
  // A mistyped `extends` would show as the base's keys missing, far from the cause: named first.
  static const std::vector<std::string> kMergeKeys{std::string(kExtends), std::string(kAddPlanners)};
  for (auto&& [key, node] : own) {
    const std::string name(key.str());
    if (nearest_name(name, kMergeKeys)) {
      reader.fail_at(static_cast<int>(key.source().begin.line), name,
                     "unknown key '" + name + "'" + did_you_mean(name, kMergeKeys));
    }
  }
  std::optional<toml::table> base;
  if (const toml::node* extends = own.get(kExtends)) {
    const fs::path written(reader.text(*extends, kExtends));
    const fs::path base_file = written.is_absolute() ? written : file.parent_path() / written;
    for (const fs::path& seen : chain) {
      if (same_file(seen, base_file)) {
        std::string cycle;
        for (const fs::path& link : chain) {
          cycle += link.filename().string() + " → ";
        }
        reader.fail(*extends, kExtends,
                    fmt::format("'{}' closes a cycle of extends: {}{}", written.string(), cycle,
                                base_file.filename().string()));
      }
    }
    std::error_code error;
    if (!fs::is_regular_file(base_file, error)) {
      reader.fail(*extends, kExtends, fmt::format("'{}' is not a readable file", base_file.string()));
    }
    base = resolve(read_file(base_file), base_file, chain, digests);
    base->erase("name"); // it names the base's results; this file's are named after it
  }
  std::optional<toml::array> added;
  if (toml::node* node = own.get(kAddPlanners)) {
    toml::array* list = node->as_array();
    if (!list) {
      reader.fail(*node, kAddPlanners, "must be an array of tables ([[add_planners]])");
    }
    added = std::move(*list);
  }
  own.erase(kExtends);
  own.erase(kAddPlanners);
  if (base) {
    merge_under(own, *base);
  }
  if (added) {
    toml::node* planners = own.get("planners");
    if (!planners) {
      own.insert("planners", std::move(*added));
    } else if (toml::array* list = planners->as_array()) {
      for (toml::node& table : *added) {
        list->push_back(std::move(table));
      }
    } else {
      reader.fail(*planners, "planners", "must be an array of tables ([[planners]]) for [[add_planners]] to add to");
    }
  }
  return own;
}

// A relative map path of the merged table, written in `origin`, made relative to `directory`.
void rebase_map_paths(toml::table& copy, const toml::table& merged, const fs::path& directory) {
  const toml::table* map = merged["map"].as_table();
  toml::table* target = copy["map"].as_table();
  if (!map || !target) {
    return;
  }
  for (const char* key : {"file", "edges"}) {
    const toml::value<std::string>* path = (*map)[key].as_string();
    if (!path || !map_path_is_relative(path->get()) || !path->source().path) {
      continue;
    }
    const fs::path origin = fs::absolute(fs::path(*path->source().path).parent_path() / path->get()).lexically_normal();
    const fs::path relative = origin.lexically_relative(fs::absolute(directory).lexically_normal());
    target->insert_or_assign(key, relative.empty() ? origin.string() : relative.generic_string());
  }
}

// The merged scenario as the text the results record (ScenarioSource::text).
std::string merged_text(const toml::table& merged, const std::vector<fs::path>& chain,
                        const std::vector<std::string>& digests) {
  toml::table copy = merged;
  rebase_map_paths(copy, merged, chain.front().parent_path());
  if (!copy.contains("name")) {
    copy.insert("name", chain.front().stem().string()); // the default name, which this text alone would not give
  }
  std::ostringstream text;
  text << "# The scenario " << chain.front().string() << " with its extends resolved by hazsim:\n";
  for (std::size_t i = 0; i < chain.size(); ++i) {
    text << "#   " << (i == 0 ? "" : "extends ") << chain[i].string() << " (sha256 " << digests[i] << ")\n";
  }
  text << "# Keys merged as scenarios/README.md says; comments are not kept.\n\n" << toml::toml_formatter(copy) << "\n";
  return text.str();
}

} // namespace

ScenarioSource scenario_source(const std::string& text, const fs::path& file) {
  ScenarioSource source;
  source.file = file;
  std::vector<std::string> digests;
  source.table = resolve(text, file, source.chain, digests);
  source.text = source.chain.size() == 1 ? text : merged_text(source.table, source.chain, digests);
  return source;
}

ScenarioSource read_scenario_source(const fs::path& file) { return scenario_source(read_file(file), file); }

} // namespace hazsim
