#include "hazsim/scenario/scenario_keys.hpp"

#include "hazsim/core/danger.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>

namespace hazsim {
namespace {

// The files named in `python`, each relative to the directory of the file that names it (an
// extended scenario's keys keep their own file).
std::vector<std::string> read_python_files(const TomlTableReader& reader, const toml::node& node) {
  std::vector<std::string> files;
  for (const toml::node& entry : reader.array(node, "python")) {
    const std::filesystem::path written = reader.text(entry, "python");
    const std::filesystem::path file =
        (written.is_absolute() ? written : std::filesystem::path(reader.file_of(entry)).parent_path() / written)
            .lexically_normal();
    std::error_code error;
    if (!std::filesystem::is_regular_file(file, error)) {
      reader.fail(entry, "python", fmt::format("no such Python file of planners: {}", file.string()));
    }
    files.push_back(file.string());
  }
  return files;
}

constexpr std::int64_t kMaxRuns = 1'000'000'000'000; // 10¹²: far beyond any sweep, far below overflow

std::vector<int> read_taus(const TomlTableReader& reader, const toml::node& node) {
  const toml::array& list = reader.array(node, "taus");
  std::vector<int> taus;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const int tau = static_cast<int>(reader.integer(list[i], indexed_key("taus", i), 1, kDangerLevels));
    if (std::find(taus.begin(), taus.end(), tau) != taus.end()) {
      reader.fail(list[i], indexed_key("taus", i), fmt::format("τ = {} is listed twice", tau));
    }
    taus.push_back(tau);
  }
  return taus;
}

// `prior`: "uniform", "test-mean", "train+val", or five positive numbers (normalised).
PriorSpec read_prior(const TomlTableReader& reader, const toml::node& node) {
  if (node.is_string()) {
    const std::string name = reader.choice(node, "prior", {"uniform", "test-mean", "train+val"});
    return *parse_named_prior(name);
  }
  if (!node.is_array()) {
    reader.fail(node, "prior", "must be \"uniform\", \"test-mean\", \"train+val\" or an array of five positive "
                               "numbers, not " + toml_type_name(node));
  }
  const toml::array& list = reader.array(node, "prior");
  if (list.size() != kDangerLevels) {
    reader.fail(node, "prior", fmt::format("an array prior needs five numbers p1..p5, not {}", list.size()));
  }
  DangerPmf values{};
  for (std::size_t d = 0; d < list.size(); ++d) {
    values[d] = reader.number(list[d], indexed_key("prior", d));
  }
  const auto prior = prior_from_values(values);
  if (!prior) {
    reader.fail(node, "prior", "every p_d must be positive (a zero would rule a level out whatever is observed)");
  }
  return *prior;
}

WorldModel read_world(const TomlTableReader& reader, const toml::node& node) {
  return reader.choice(node, "world", kWorldModelWords);
}

ImageDraw read_images(const TomlTableReader& reader, const toml::node& node) {
  return reader.choice(node, "images", kImageDrawWords);
}

std::uint32_t read_sensing_range(const TomlTableReader& reader, const toml::node& node) {
  return static_cast<std::uint32_t>(reader.integer(node, "sensing_range", 1, kMaxSensingRange));
}

template <class Enum> nlohmann::ordered_json word(const EnumText<Enum>& words, Enum value) {
  return std::string(words.name(value));
}

const std::array<ScenarioKey, 13> kKeys{{
    {"seed", true, false, false, true,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       s.seed = static_cast<std::uint64_t>(r.integer(*n, "seed", 0, std::numeric_limits<std::int64_t>::max()));
     },
     [](const Scenario& s) { return nlohmann::ordered_json(s.seed); }},
    {"runs", true, false, false, true,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       s.runs = static_cast<std::uint64_t>(r.integer(*n, "runs", 1, kMaxRuns));
     },
     [](const Scenario& s) { return nlohmann::ordered_json(s.runs); }},
    {"precision", false, false, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         const double h = r.number(*n, "precision");
         if (!(h > 0 && h < 0.5)) {
           r.fail(*n, "precision", "a half-width must lie in (0, 0.5), e.g. 0.02");
         }
         s.precision = h;
       }
     },
     [](const Scenario& s) { return s.precision ? nlohmann::ordered_json(*s.precision) : nlohmann::ordered_json(); }},
    {"max_runs", false, false, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         if (!s.precision) {
           r.fail(*n, "max_runs", "caps a precision target's runs: give precision too (or set runs)");
         }
         s.max_runs = static_cast<std::uint64_t>(r.integer(*n, "max_runs", 1, kMaxRuns));
       }
     },
     [](const Scenario& s) { return s.max_runs ? nlohmann::ordered_json(*s.max_runs) : nlohmann::ordered_json(); }},
    {"taus", true, false, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) { s.taus = read_taus(r, *n); },
     [](const Scenario& s) { return nlohmann::ordered_json(s.taus); }},
    {"world", false, true, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.world = read_world(r, *n);
       }
     },
     [](const Scenario& s) { return word(kWorldModelWords, s.world); }},
    {"images", false, true, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.images = read_images(r, *n);
       }
     },
     [](const Scenario& s) { return word(kImageDrawWords, s.images); }},
    {"python", false, false, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.python_files = read_python_files(r, *n);
       }
     },
     // Not in the resolved scenario (null): the files' paths differ between checkouts, the key is in
     // the scenario's text (whose SHA-256 is), and what the files define is the planners' names and
     // parameters, recorded with the planners.
     [](const Scenario&) { return nlohmann::ordered_json(nullptr); }},
    {"step_cap", false, false, true, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       // By default four times the vertices: enough for any sensible route, a bound on any loop.
       s.step_cap = n ? static_cast<std::uint64_t>(r.integer(*n, "step_cap", 1, std::numeric_limits<std::uint32_t>::max()))
                      : 4 * static_cast<std::uint64_t>(s.graph.vertex_count());
     },
     [](const Scenario& s) { return nlohmann::ordered_json(s.step_cap); }},
    {"speed", false, false, false, false,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.speed = r.number(*n, "speed");
         if (!(s.speed > 0)) {
           r.fail(*n, "speed", "must be positive");
         }
       }
     },
     [](const Scenario& s) { return nlohmann::ordered_json(s.speed); }},
    {"records", false, false, false, true,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.records = r.choice(*n, "records", kRecordsModeWords);
       }
     },
     [](const Scenario& s) { return word(kRecordsModeWords, s.records); }},
    {"sensing_range", false, true, false, true,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.sensing_range = read_sensing_range(r, *n);
       }
     },
     [](const Scenario& s) { return nlohmann::ordered_json(s.sensing_range); }},
    {"prior", false, true, false, true,
     [](const TomlTableReader& r, const toml::node* n, Scenario& s) {
       if (n) {
         s.prior = read_prior(r, *n);
       }
     },
     [](const Scenario& s) { return nlohmann::ordered_json(s.prior.name()); }},
}};

} // namespace

std::span<const ScenarioKey> scenario_keys() { return kKeys; }

void add_resolved_keys(const Scenario& scenario, nlohmann::ordered_json& document) {
  for (const ScenarioKey& key : kKeys) {
    if (nlohmann::ordered_json value = key.resolved(scenario); !value.is_null()) {
      document[std::string(key.name)] = std::move(value);
    }
  }
}

std::vector<std::string> scenario_python_files(const ScenarioSource& source) {
  const TomlTableReader reader(source.table, "", source.file);
  const toml::node* node = source.table.get("python");
  return node ? read_python_files(reader, *node) : std::vector<std::string>{};
}

const ScenarioKey* find_scenario_key(std::string_view name) {
  const auto found = std::find_if(kKeys.begin(), kKeys.end(), [&](const ScenarioKey& key) { return key.name == name; });
  return found == kKeys.end() ? nullptr : &*found;
}

void read_scenario_keys(TomlTableReader& reader, Scenario& scenario, bool after_map) {
  for (const ScenarioKey& key : kKeys) {
    if (key.after_map == after_map) {
      key.read(reader, key.required ? &reader.require(key.name) : reader.get(key.name), scenario);
    }
  }
}

} // namespace hazsim
