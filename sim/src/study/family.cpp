#include "hazsim/study/family.hpp"

#include "hazsim/scenario/scenario_keys.hpp"

#include "hazsim/io/text_file.hpp"
#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <set>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

double probability(TomlTableReader& reader, std::string_view key, double fallback) {
  const toml::node* node = reader.get(key);
  if (!node) {
    return fallback;
  }
  const double value = reader.number(*node, key);
  if (!(value >= 0 && value <= 1)) {
    reader.fail(*node, key, "must lie in [0, 1]");
  }
  return value;
}

std::vector<std::string> scene_list(TomlTableReader& reader, std::string_view key) {
  std::vector<std::string> scenes;
  const toml::node* node = reader.get(key);
  if (!node) {
    return scenes;
  }
  const toml::array& list = reader.array(*node, key);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string scene = reader.text(list[i], indexed_key(key, i));
    if (scene.find('/') == std::string::npos) {
      reader.fail(list[i], indexed_key(key, i), "a scene is named \"movie/scene\", e.g. \"Titanic/InitialHit_142\"");
    }
    if (std::find(scenes.begin(), scenes.end(), scene) != scenes.end()) {
      reader.fail(list[i], indexed_key(key, i), "scene '" + scene + "' is listed twice");
    }
    scenes.push_back(scene);
  }
  return scenes;
}

// A rate per second: positive and finite.
double positive_rate(TomlTableReader& reader, std::string_view key, double fallback) {
  const toml::node* node = reader.get(key);
  if (!node) {
    return fallback;
  }
  const double value = reader.number(*node, key);
  if (value <= 0) {
    reader.fail(*node, key, "must be a positive rate (per second)");
  }
  return value;
}

void read_fire_spread(TomlTableReader& reader, GeneratorSpec& generator) {
  generator.ignitions = static_cast<std::uint32_t>(reader.integer_or("ignitions", generator.ignitions, 1, 1000));
  generator.rate_low = positive_rate(reader, "rate_low", generator.rate_low);
  generator.rate_high = positive_rate(reader, "rate_high", generator.rate_high);
  if (generator.rate_high < generator.rate_low) {
    reader.fail_at(generator.line, "rate_high", "must be at least rate_low");
  }
  if (const toml::node* known = reader.get("known")) {
    generator.known = reader.flag(*known, "known");
  }
}

GeneratorSpec read_generator(TomlTableReader& root) {
  const toml::node& node = root.require("generator");
  TomlTableReader reader(root.subtable(node, "generator"), "generator", root.file());
  GeneratorSpec generator;
  generator.line = reader.table_line();
  const std::string kind =
      reader.choice(reader.require("kind"), "kind", kGeneratorKindWords.words());
  generator.kind = *kGeneratorKindWords.parse(kind);
  generator.seed = static_cast<std::uint64_t>(reader.integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
  generator.intact_scene = reader.text_or("intact_scene", "");
  generator.hazard_scenes = scene_list(reader, "hazard_scenes");
  // Each kind reads only its own parameters: another kind's key is refused as unknown.
  switch (generator.kind) {
  case GeneratorKind::random_segments:
    generator.intact_probability = probability(reader, "intact_probability", generator.intact_probability);
    generator.mixed_probability = probability(reader, "mixed_probability", generator.mixed_probability);
    break;
  case GeneratorKind::random_blobs:
    generator.blobs = static_cast<std::uint32_t>(reader.integer_or("blobs", generator.blobs, 1, 1000));
    generator.radius = static_cast<std::uint32_t>(reader.integer_or("radius", generator.radius, 0, 1000));
    generator.hazard_probability = probability(reader, "hazard_probability", generator.hazard_probability);
    break;
  case GeneratorKind::decision_point:
    generator.radius = static_cast<std::uint32_t>(reader.integer_or("radius", generator.radius, 0, 1000));
    break;
  case GeneratorKind::fire_spread: read_fire_spread(reader, generator); break;
  }
  reader.finish();
  return generator;
}

std::vector<VariantSpec> read_variants(TomlTableReader& root, const GeneratorSpec& generator) {
  std::vector<VariantSpec> variants;
  const toml::node* node = root.get("variants");
  if (!node) {
    return variants;
  }
  std::set<std::string> names{"base"};
  for (TomlTableReader& reader : root.tables(*node, "variants")) {
    VariantSpec variant;
    variant.line = reader.table_line();
    variant.name = unique_plain_name(reader, names, "variant", "it names files", " ('base' is the family itself)");
    std::vector<std::string_view> overridable;
    for (const ScenarioKey& key : scenario_keys()) {
      if (!key.overridable) {
        continue;
      }
      overridable.push_back(key.name);
      if (const toml::node* value = reader.get(key.name)) {
        check_override(reader, key.name, *value);
        variant.overrides.insert_or_assign(key.name, *value);
      }
    }
    if (const toml::node* scale = reader.get("spread_rate_scale")) {
      if (generator.kind != GeneratorKind::fire_spread) {
        reader.fail(*scale, "spread_rate_scale", "only a fire-spread generator draws a spread rate to scale");
      }
      variant.spread_rate_scale = reader.number(*scale, "spread_rate_scale");
      if (*variant.spread_rate_scale <= 0) {
        reader.fail(*scale, "spread_rate_scale", "must be a positive number");
      }
    }
    reader.finish();
    if (variant.overrides.empty() && !variant.spread_rate_scale) {
      reader.fail_at(variant.line, "", fmt::format("a variant overrides at least one of {}{}", fmt::join(overridable, ", "),
                                                   generator.kind == GeneratorKind::fire_spread ? ", spread_rate_scale" : ""));
    }
    variants.push_back(std::move(variant));
  }
  return variants;
}

} // namespace

FamilySpec parse_family(const std::string& text, const fs::path& file) {
  const toml::table root = parse_toml(text, file);
  TomlTableReader reader(root, "", file);
  FamilySpec family;
  static_cast<StudyFileHeader&>(family) = read_study_file_header(reader, file, text);
  const fs::path base(reader.text(reader.require("base"), "base"));
  family.base = base.is_absolute() ? base : file.parent_path() / base;
  family.count = static_cast<std::uint32_t>(reader.integer("count", 1, kMaxFamilyScenarios));
  if (const toml::node* runs = reader.get("runs")) {
    family.runs = static_cast<std::uint64_t>(reader.integer(*runs, "runs", 1, 1'000'000'000'000));
  }
  family.generator = read_generator(reader);
  family.variants = read_variants(reader, family.generator);
  if (const toml::node* planners = reader.get("planners")) {
    // Checked where they are used: in every generated scenario, against the registry.
    family.planners = reader.array(*planners, "planners");
  }
  reader.finish();
  return family;
}

FamilySpec load_family(const fs::path& file) { return parse_family(read_file(file), file); }

std::string unique_plain_name(TomlTableReader& reader, std::set<std::string>& taken, std::string_view what,
                              std::string_view why, std::string_view twice_note) {
  const toml::node& node = reader.require("name");
  std::string name = reader.text(node, "name");
  if (!is_plain_name(name)) {
    reader.fail(node, "name", fmt::format("a {} name is letters, digits, '-', '_' and '.' ({})", what, why));
  }
  if (!taken.insert(name).second) {
    reader.fail(node, "name", fmt::format("{} name '{}' is used twice{}", what, name, twice_note));
  }
  return name;
}

StudyFileHeader read_study_file_header(TomlTableReader& reader, const fs::path& file, const std::string& text) {
  return {file, text, reader.text_or("name", file.stem().string()), reader.text_or("description", "")};
}

bool is_plain_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
  });
}

std::vector<std::string> variant_names(const FamilySpec& family) {
  std::vector<std::string> names{"base"};
  for (const VariantSpec& variant : family.variants) {
    names.push_back(variant.name);
  }
  return names;
}

} // namespace hazsim
