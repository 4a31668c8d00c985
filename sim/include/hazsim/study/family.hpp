#pragma once
//! \file family.hpp
//! A scenario family (`hazsim study FAMILY.toml`): a base scenario, a generator that makes `count`
//! scenarios from it by drawing hazards with its own seed, and optional variants that override how
//! the team senses (e.g. `sensing_range`, `prior`). The family without overrides is variant `base`.
//! A family file is pre-registered: its seeds are fixed in the file before anything is run, so
//! its scenarios are a sample of hazard assignments, not a selection. Keys in scenarios/README.md.
//!
//! ```toml
//! name = "school-segments"
//! base = "../iros22.toml"        # relative to the family file
//! count = 30
//! [generator]
//! kind = "random-segments"       # or "random-blobs", "decision-point"
//! seed = 1216
//! [[variants]]
//! name = "range-2"
//! sensing_range = 2
//! ```

#include "hazsim/core/enum_text.hpp"
#include "hazsim/core/danger.hpp"
#include "hazsim/io/toml_table_reader.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace hazsim {

enum class GeneratorKind {
  random_segments, //!< each of the base's segments gets a random test scene, or stays intact
  random_blobs,    //!< n hazard blobs of radius r arcs at random centres, each vertex hit with probability q
  decision_point,  //!< one hazard on the baseline's route, with an intact way round it
  fire_spread,     //!< the base's scenes, and a fire spreading from random ignitions at a random rate
};

//! "random-segments", "random-blobs", "decision-point".
inline const EnumText<GeneratorKind> kGeneratorKindWords{{GeneratorKind::random_segments, "random-segments"},
                                                         {GeneratorKind::random_blobs, "random-blobs"},
                                                         {GeneratorKind::decision_point, "decision-point"},
                                                         {GeneratorKind::fire_spread, "fire-spread"}};
inline std::string_view generator_kind_name(GeneratorKind kind) { return kGeneratorKindWords.name(kind); }

//! How the family's scenarios are drawn. Scenes are test-set "movie/scene" ids.
struct GeneratorSpec {
  GeneratorKind kind = GeneratorKind::random_segments;
  std::uint64_t seed = 0;
  //! The scene of undamaged places; default: the test scene whose images' mean true danger is lowest.
  std::string intact_scene;
  //! The scenes a hazard draws from; default: every other test scene.
  std::vector<std::string> hazard_scenes;
  // random-segments
  double intact_probability = 0.5; //!< a segment stays intact
  double mixed_probability = 0.5;  //!< a damaged segment's pool also holds the intact images
  // random-blobs
  std::uint32_t blobs = 2;
  double hazard_probability = 0.8; //!< q: a vertex inside a blob is damaged
  // random-blobs and decision-point
  std::uint32_t radius = 1; //!< arcs from a blob's centre (links taken both ways)
  // fire-spread: ignition-spread (docs/semantics.md §3.7) with exponential delays
  std::uint32_t ignitions = 1;     //!< vertices burning from time 0, drawn among those neither exit nor start
  double rate_low = 1.0 / 240;     //!< the rate (per second) is log-uniform on [rate_low, rate_high]
  double rate_high = 1.0 / 15;
  bool known = true;               //!< the scenarios' `known`: planners are told the model
  int line = 0;
};

//! A variant: a name and the top-level scenario keys it overrides (the ScenarioKeys marked overridable, scenario_keys.hpp).
struct VariantSpec {
  std::string name;
  toml::table overrides;
  //! `spread_rate_scale` (fire-spread only): the generated spread rate is multiplied by it, so the
  //! variants of a scenario are the same fire, faster or slower.
  std::optional<double> spread_rate_scale;
  int line = 0;
};

//! What a family file and a leaderboard file begin with.
struct StudyFileHeader {
  std::filesystem::path file;
  std::string text; //!< the file's content
  std::string name; //!< `name`, else the file's stem
  std::string description;
};

//! The header of the study file `file` holding `text`, whose top-level table `reader` reads.
StudyFileHeader read_study_file_header(TomlTableReader& reader, const std::filesystem::path& file,
                                       const std::string& text);

struct FamilySpec : StudyFileHeader {
  std::filesystem::path base; //!< the base scenario, resolved against the family file's directory
  std::uint32_t count = 0;
  std::optional<std::uint64_t> runs; //!< replaces the base's runs
  GeneratorSpec generator;
  std::vector<VariantSpec> variants; //!< without `base`, which every family has
  //! `[[planners]]` that replace the base's (empty: the base's planners).
  toml::array planners;
  //! Top-level scenario keys set in every generated scenario, after `runs` and `planners` and before
  //! a variant's (not read from a family file: a leaderboard sets its runs, taus, planners and
  //! baseline so).
  toml::table overrides;
};

//! Whether a name may name a file or directory of a study's output: letters, digits, '-', '_', '.'.
bool is_plain_name(const std::string& name);
//! The required `name` of a table of `[[variants]]` or `[[sets]]`: plain (it names files or a
//! directory: `why`) and not in `taken` (which then holds it). The errors say "a <what> name is …"
//! and "<what> name '…' is used twice<twice_note>".
std::string unique_plain_name(TomlTableReader& reader, std::set<std::string>& taken, std::string_view what,
                              std::string_view why, std::string_view twice_note = "");

//! The largest count of scenarios a family may generate.
inline constexpr std::uint32_t kMaxFamilyScenarios = 100'000;

//! Reads and checks a family from its text (no I/O; the base is only named here).
FamilySpec parse_family(const std::string& text, const std::filesystem::path& file);
//! Reads a family file.
FamilySpec load_family(const std::filesystem::path& file);

//! The variant names of a family, `base` first.
std::vector<std::string> variant_names(const FamilySpec& family);

} // namespace hazsim
