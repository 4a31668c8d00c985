#include "hazsim/scenario/scenario.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/file_io.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/map/map_io.hpp"
#include "hazsim/core/paths.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace hazsim {
namespace fs = std::filesystem;

std::string_view world_model_name(WorldModel model) {
  return model == WorldModel::per_transition ? "per-transition" : "static";
}

std::string_view image_draw_name(ImageDraw draw) { return draw == ImageDraw::per_run ? "per-run" : "fixed"; }

std::string_view records_mode_name(RecordsMode mode) { return mode == RecordsMode::all ? "all" : "none"; }

std::optional<RecordsMode> parse_records_mode(std::string_view text) {
  if (text == "all") {
    return RecordsMode::all;
  }
  if (text == "none") {
    return RecordsMode::none;
  }
  return std::nullopt;
}

namespace {

constexpr std::int64_t kMaxRuns = 1'000'000'000'000; // 10¹²: far beyond any sweep, far below overflow

std::string type_name(const toml::node& node) {
  switch (node.type()) {
  case toml::node_type::table: return "a table";
  case toml::node_type::array: return "an array";
  case toml::node_type::string: return "a string";
  case toml::node_type::integer: return "an integer";
  case toml::node_type::floating_point: return "a float";
  case toml::node_type::boolean: return "a boolean";
  case toml::node_type::date: return "a date";
  case toml::node_type::time: return "a time";
  case toml::node_type::date_time: return "a date-time";
  default: return "nothing";
  }
}

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

// Reads one TOML table, remembering which keys were read so that the rest can be refused.
class TableReader {
public:
  TableReader(const toml::table& table, std::string path, const fs::path& file)
      : table_(table), path_(std::move(path)), file_(file.string()) {}

  std::string key_path(std::string_view key) const {
    if (key.empty() || path_.empty()) {
      return path_ + std::string(key);
    }
    return path_ + "." + std::string(key);
  }
  std::string place(int line, std::string_view key) const {
    return fmt::format("line {} ({})", line, key_path(key));
  }
  [[noreturn]] void fail(const toml::node& node, std::string_view key, const std::string& problem) const {
    throw InputError(file_, place(line_of(node), key), problem);
  }
  [[noreturn]] void fail_at(int line, std::string_view key, const std::string& problem) const {
    throw InputError(file_, place(line, key), problem);
  }
  int table_line() const { return line_of(table_); }
  const std::string& file() const { return file_; }

  const toml::node* get(std::string_view key) {
    read_.insert(std::string(key));
    return table_.get(key);
  }
  const toml::node& require(std::string_view key) {
    const toml::node* node = get(key);
    if (!node) {
      fail_at(table_line(), key, "missing key '" + std::string(key) + "'");
    }
    return *node;
  }

  std::int64_t integer(const toml::node& node, std::string_view key, std::int64_t low, std::int64_t high) const {
    if (!node.is_integer()) {
      fail(node, key, "must be an integer, not " + type_name(node));
    }
    const std::int64_t value = node.as_integer()->get();
    if (value < low || value > high) {
      fail(node, key, fmt::format("{} is out of range {}..{}", value, low, high));
    }
    return value;
  }
  std::int64_t integer(std::string_view key, std::int64_t low, std::int64_t high) {
    return integer(require(key), key, low, high);
  }
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t low, std::int64_t high) {
    const toml::node* node = get(key);
    return node ? integer(*node, key, low, high) : fallback;
  }

  double number(const toml::node& node, std::string_view key) const {
    double value = 0;
    if (node.is_integer()) {
      value = static_cast<double>(node.as_integer()->get());
    } else if (node.is_floating_point()) {
      value = node.as_floating_point()->get();
    } else {
      fail(node, key, "must be a number, not " + type_name(node));
    }
    if (!std::isfinite(value)) {
      fail(node, key, "must be finite");
    }
    return value;
  }

  std::string text(const toml::node& node, std::string_view key) const {
    if (!node.is_string()) {
      fail(node, key, "must be a string, not " + type_name(node));
    }
    return std::string(node.as_string()->get());
  }
  std::string text_or(std::string_view key, std::string fallback) {
    const toml::node* node = get(key);
    return node ? text(*node, key) : fallback;
  }

  bool flag(const toml::node& node, std::string_view key) const {
    if (!node.is_boolean()) {
      fail(node, key, "must be true or false, not " + type_name(node));
    }
    return node.as_boolean()->get();
  }

  const toml::array& array(const toml::node& node, std::string_view key, bool allow_empty = false) const {
    const toml::array* array = node.as_array();
    if (!array) {
      fail(node, key, "must be an array, not " + type_name(node));
    }
    if (!allow_empty && array->empty()) {
      fail(node, key, "must not be empty");
    }
    return *array;
  }

  // A vertex id: an integer or a string.
  std::string vertex_id(const toml::node& node, std::string_view key) const {
    if (node.is_integer()) {
      return std::to_string(node.as_integer()->get());
    }
    if (node.is_string()) {
      return std::string(node.as_string()->get());
    }
    fail(node, key, "a vertex id must be an integer or a string, not " + type_name(node));
  }

  //! Refuses every key that was not read.
  void finish(std::initializer_list<std::string_view> also_allowed = {}) const {
    for (auto&& [key, node] : table_) {
      const std::string name(key.str());
      if (read_.count(name) == 0 && std::find(also_allowed.begin(), also_allowed.end(), name) == also_allowed.end()) {
        throw InputError(file_, fmt::format("line {} ({})", key.source().begin.line, key_path(name)), "unknown key");
      }
    }
  }

private:
  const toml::table& table_;
  std::string path_;
  std::string file_;
  std::set<std::string> read_;
};

std::string indexed(std::string_view key, std::size_t i) { return fmt::format("{}[{}]", key, i); }

// "@data/…" is relative to the data directory; anything else to the scenario's directory.
fs::path resolve_path(const std::string& path, const fs::path& scenario_file, TableReader& reader, const toml::node& node,
                      std::string_view key) {
  constexpr std::string_view data_prefix = "@data/";
  if (path.starts_with(data_prefix)) {
    const auto root = paths::locate_data();
    if (!root) {
      reader.fail(node, key, "no data directory found for '@data/' (set HAZSIM_DATA, or run `make setup`)");
    }
    return root->directory / path.substr(data_prefix.size());
  }
  const fs::path given(path);
  return given.is_absolute() ? given : scenario_file.parent_path() / given;
}

Vertex vertex_from_table(TableReader& reader) {
  Vertex vertex;
  const toml::node& id = reader.require("id");
  vertex.id = reader.vertex_id(id, "id");
  vertex.integer_id = id.is_integer();
  const toml::node* x = reader.get("x");
  const toml::node* y = reader.get("y");
  if ((x == nullptr) != (y == nullptr)) {
    reader.fail_at(reader.table_line(), x ? "y" : "x", "give both x and y, or neither");
  }
  if (x) {
    vertex.has_position = true;
    vertex.x = reader.number(*x, "x");
    vertex.y = reader.number(*y, "y");
  }
  if (const toml::node* floor = reader.get("floor")) {
    vertex.floor = static_cast<int>(reader.integer(*floor, "floor", -1000, 1000));
  }
  vertex.room = reader.text_or("room", "");
  if (const toml::node* exit = reader.get("exit")) {
    vertex.exit = reader.flag(*exit, "exit");
  }
  reader.finish();
  return vertex;
}

// [map]: the base map file and the scenario's additions.
Graph read_scenario_map(TableReader& reader, const fs::path& file, std::string& source) {
  const toml::node& file_node = reader.require("file");
  const fs::path map_file = resolve_path(reader.text(file_node, "file"), file, reader, file_node, "file");
  fs::path edges_file;
  if (const toml::node* edges = reader.get("edges")) {
    edges_file = resolve_path(reader.text(*edges, "edges"), file, reader, *edges, "edges");
  }
  Graph base = read_map(map_file, edges_file);
  source = fmt::format("{} (sha256 {})", map_file.string(), sha256_file(map_file));
  if (map_file.extension() != ".json") {
    const fs::path edges = edges_file.empty() ? authors_edges_file(map_file) : edges_file;
    source += fmt::format(", {} (sha256 {})", edges.string(), sha256_file(edges));
  }
  GraphBuilder builder(file.string(), base);
  std::size_t added_vertices = 0;
  std::size_t added_links = 0;
  if (const toml::node* vertices = reader.get("vertices")) {
    const toml::array& list = reader.array(*vertices, "vertices");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const toml::table* table = list[i].as_table();
      if (!table) {
        reader.fail(list[i], indexed("vertices", i), "must be a table ([[map.vertices]])");
      }
      TableReader entry(*table, reader.key_path(indexed("vertices", i)), file);
      builder.add_vertex(vertex_from_table(entry), entry.place(entry.table_line(), ""));
      ++added_vertices;
    }
  }
  if (const toml::node* links = reader.get("links")) {
    const toml::array& list = reader.array(*links, "links");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const toml::table* table = list[i].as_table();
      if (!table) {
        reader.fail(list[i], indexed("links", i), "must be a table ([[map.links]])");
      }
      TableReader entry(*table, reader.key_path(indexed("links", i)), file);
      const std::string source_id = entry.vertex_id(entry.require("source"), "source");
      const std::string target_id = entry.vertex_id(entry.require("target"), "target");
      std::optional<double> length;
      if (const toml::node* node = entry.get("length")) {
        length = entry.number(*node, "length");
      }
      entry.finish();
      builder.add_link(source_id, target_id, length, entry.place(entry.table_line(), ""));
      ++added_links;
    }
  }
  reader.finish();
  if (added_vertices + added_links > 0) {
    source += fmt::format("; the scenario adds {} vertices and {} links", added_vertices, added_links);
  }
  return std::move(builder).build();
}

std::vector<std::string> vertex_ids(TableReader& reader, const toml::node& node, std::string_view key) {
  std::vector<std::string> ids;
  if (node.is_array()) {
    const toml::array& list = reader.array(node, key);
    for (std::size_t i = 0; i < list.size(); ++i) {
      ids.push_back(reader.vertex_id(list[i], indexed(key, i)));
    }
  } else {
    ids.push_back(reader.vertex_id(node, key));
  }
  std::set<std::string> seen;
  for (const std::string& id : ids) {
    if (!seen.insert(id).second) {
      reader.fail(node, key, "vertex '" + id + "' is listed twice");
    }
  }
  return ids;
}

std::vector<VertexIndex> lookup_vertices(const TableReader& reader, const Graph& graph, const toml::node& node,
                                         std::string_view key, const std::vector<std::string>& ids) {
  std::vector<VertexIndex> vertices;
  for (const std::string& id : ids) {
    const auto v = graph.find(id);
    if (!v) {
      reader.fail(node, key, "unknown vertex id '" + id + "'");
    }
    vertices.push_back(*v);
  }
  return vertices;
}

std::vector<int> read_taus(TableReader& reader) {
  const toml::node& node = reader.require("taus");
  const toml::array& list = reader.array(node, "taus");
  std::vector<int> taus;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const int tau = static_cast<int>(reader.integer(list[i], indexed("taus", i), 1, kDangerLevels));
    if (std::find(taus.begin(), taus.end(), tau) != taus.end()) {
      reader.fail(list[i], indexed("taus", i), fmt::format("τ = {} is listed twice", tau));
    }
    taus.push_back(tau);
  }
  return taus;
}

SegmentSpec read_segment(TableReader& reader, const Graph& graph, bool& takes_remaining) {
  SegmentSpec segment;
  segment.line = reader.table_line();
  segment.name = reader.text(reader.require("name"), "name");
  const toml::node& vertices = reader.require("vertices");
  takes_remaining = vertices.is_string() && vertices.as_string()->get() == "remaining";
  if (!takes_remaining) {
    if (vertices.is_string()) {
      reader.fail(vertices, "vertices", "must be an array of vertex ids or \"remaining\"");
    }
    segment.vertices = lookup_vertices(reader, graph, vertices, "vertices", vertex_ids(reader, vertices, "vertices"));
  }
  segment.vertices_line = line_of(vertices);
  const toml::node& scenes = reader.require("scenes");
  const toml::array& list = reader.array(scenes, "scenes");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string scene = reader.text(list[i], indexed("scenes", i));
    if (scene.find('/') == std::string::npos) {
      reader.fail(list[i], indexed("scenes", i), "a scene is named \"movie/scene\", e.g. \"Titanic/InitialHit_142\"");
    }
    if (std::find(segment.scenes.begin(), segment.scenes.end(), scene) != segment.scenes.end()) {
      reader.fail(list[i], indexed("scenes", i), "scene '" + scene + "' is listed twice");
    }
    segment.scenes.push_back(scene);
    segment.scene_lines.push_back(line_of(list[i]));
  }
  reader.finish();
  return segment;
}

// Assigns every vertex to exactly one segment.
std::vector<std::uint32_t> assign_segments(std::vector<SegmentSpec>& segments, std::optional<std::size_t> remaining,
                                           const Graph& graph, const fs::path& file) {
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> segment_of(graph.vertex_count(), none);
  for (std::uint32_t s = 0; s < segments.size(); ++s) {
    for (VertexIndex v : segments[s].vertices) {
      if (segment_of[v] != none) {
        throw InputError(file.string(), fmt::format("line {} (segments[{}].vertices)", segments[s].vertices_line, s),
                         fmt::format("vertex '{}' is already in segment '{}'", graph.vertex(v).id,
                                     segments[segment_of[v]].name));
      }
      segment_of[v] = s;
    }
  }
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    if (segment_of[v] != none) {
      continue;
    }
    if (!remaining) {
      throw InputError(file.string(), "segments",
                       fmt::format("vertex '{}' is in no segment (add it to one, or give one segment "
                                   "vertices = \"remaining\")",
                                   graph.vertex(v).id));
    }
    segment_of[v] = static_cast<std::uint32_t>(*remaining);
    segments[*remaining].vertices.push_back(v);
  }
  return segment_of;
}

PlannerParameters::Value parameter_value(const TableReader& reader, const toml::node& node, std::string_view key) {
  if (node.is_boolean()) {
    return node.as_boolean()->get();
  }
  if (node.is_integer()) {
    return node.as_integer()->get();
  }
  if (node.is_floating_point()) {
    return node.as_floating_point()->get();
  }
  if (node.is_string()) {
    return std::string(node.as_string()->get());
  }
  reader.fail(node, key, "a planner parameter must be a boolean, integer, float or string, not " + type_name(node));
}

std::string known_list(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) {
    list += (list.empty() ? "" : ", ") + name;
  }
  return list;
}

PlannerSpec read_planner(const toml::table& table, std::string path, const fs::path& file,
                         const PlannerRegistry& registry) {
  TableReader reader(table, std::move(path), file);
  PlannerSpec spec;
  spec.line = reader.table_line();
  const toml::node& name = reader.require("name");
  spec.name = reader.text(name, "name");
  if (!registry.contains(spec.name)) {
    reader.fail(name, "name", "unknown planner '" + spec.name + "' (known: " + known_list(registry.names()) + ")");
  }
  spec.label = reader.text_or("label", spec.name);
  const toml::node& modalities = reader.require("modalities");
  const toml::array& list = reader.array(modalities, "modalities");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string key = indexed("modalities", i);
    const std::string text = reader.text(list[i], key);
    const auto modality = parse_modality(text);
    if (!modality) {
      reader.fail(list[i], key,
                  "unknown modality '" + text + "' (known: no-sensor, vision, L-k, VL-k with k ≥ 1, full-knowledge, oracle)");
    }
    if (std::find(spec.modalities.begin(), spec.modalities.end(), *modality) != spec.modalities.end()) {
      reader.fail(list[i], key, "modality '" + text + "' is listed twice");
    }
    spec.modalities.push_back(*modality);
    spec.modality_lines.push_back(line_of(list[i]));
  }
  std::map<std::string, int> parameter_line;
  for (auto&& [key, node] : table) {
    const std::string k(key.str());
    if (k == "name" || k == "label" || k == "modalities") {
      continue;
    }
    spec.parameters.set(k, parameter_value(reader, node, k));
    parameter_line[k] = static_cast<int>(key.source().begin.line);
  }
  try {
    (void)registry.create(spec.name, spec.parameters);
  } catch (const PlannerParameterError& error) {
    const auto line = parameter_line.find(error.key());
    reader.fail_at(line == parameter_line.end() ? spec.line : line->second, error.key(), error.what());
  }
  return spec;
}

} // namespace

Scenario parse_scenario(const std::string& text, const fs::path& file, const PlannerRegistry& registry) {
  toml::table root;
  try {
    root = toml::parse(text, file.string());
  } catch (const toml::parse_error& error) {
    throw InputError(file.string(), fmt::format("line {}", error.source().begin.line),
                     std::string(error.description()));
  }
  Scenario scenario;
  scenario.file = file;
  scenario.text = text;
  TableReader reader(root, "", file);
  scenario.name = reader.text_or("name", file.stem().string());
  scenario.description = reader.text_or("description", "");
  scenario.seed = static_cast<std::uint64_t>(reader.integer("seed", 0, std::numeric_limits<std::int64_t>::max()));
  scenario.runs = static_cast<std::uint64_t>(reader.integer("runs", 1, kMaxRuns));
  scenario.taus = read_taus(reader);
  if (const toml::node* world = reader.get("world")) {
    const std::string value = reader.text(*world, "world");
    if (value != "per-transition" && value != "static") {
      reader.fail(*world, "world", "must be \"per-transition\" or \"static\", not \"" + value + "\"");
    }
    scenario.world = value == "static" ? WorldModel::static_world : WorldModel::per_transition;
  }
  if (const toml::node* images = reader.get("images")) {
    const std::string value = reader.text(*images, "images");
    if (value != "per-run" && value != "fixed") {
      reader.fail(*images, "images", "must be \"per-run\" or \"fixed\", not \"" + value + "\"");
    }
    scenario.images = value == "fixed" ? ImageDraw::fixed : ImageDraw::per_run;
  }
  if (const toml::node* records = reader.get("records")) {
    const std::string value = reader.text(*records, "records");
    const std::optional<RecordsMode> mode = parse_records_mode(value);
    if (!mode) {
      reader.fail(*records, "records", "must be \"all\" or \"none\", not \"" + value + "\"");
    }
    scenario.records = *mode;
  }
  if (const toml::node* speed = reader.get("speed")) {
    scenario.speed = reader.number(*speed, "speed");
    if (!(scenario.speed > 0)) {
      reader.fail(*speed, "speed", "must be positive");
    }
  }

  const toml::node& map_node = reader.require("map");
  if (!map_node.is_table()) {
    reader.fail(map_node, "map", "must be a table ([map])");
  }
  TableReader map_reader(*map_node.as_table(), "map", file);
  Graph graph = read_scenario_map(map_reader, file, scenario.map_source);

  if (const toml::node* exits = reader.get("exits")) {
    GraphBuilder builder(file.string(), graph);
    builder.replace_exits(vertex_ids(reader, *exits, "exits"), reader.place(line_of(*exits), "exits"));
    graph = std::move(builder).build();
  }
  scenario.graph = std::move(graph);
  const toml::node& start = reader.require("start");
  scenario.starts = lookup_vertices(reader, scenario.graph, start, "start", vertex_ids(reader, start, "start"));
  require_reachable_exit(scenario.graph, scenario.starts, file.string(), reader.place(line_of(start), "start"));
  scenario.step_cap = static_cast<std::uint64_t>(reader.integer_or(
      "step_cap", 4 * static_cast<std::int64_t>(scenario.graph.vertex_count()), 1, std::numeric_limits<std::uint32_t>::max()));

  const toml::node& segments_node = reader.require("segments");
  const toml::array& segments = reader.array(segments_node, "segments");
  std::optional<std::size_t> remaining;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const toml::table* table = segments[i].as_table();
    if (!table) {
      reader.fail(segments[i], indexed("segments", i), "must be a table ([[segments]])");
    }
    TableReader segment_reader(*table, indexed("segments", i), file);
    bool takes_remaining = false;
    SegmentSpec segment = read_segment(segment_reader, scenario.graph, takes_remaining);
    for (const SegmentSpec& other : scenario.segments) {
      if (other.name == segment.name) {
        segment_reader.fail_at(segment.line, "name", "segment name '" + segment.name + "' is used twice");
      }
    }
    if (takes_remaining) {
      if (remaining) {
        segment_reader.fail_at(segment.line, "vertices", "only one segment may take the \"remaining\" vertices");
      }
      remaining = i;
    }
    scenario.segments.push_back(std::move(segment));
  }
  scenario.segment_of_vertex = assign_segments(scenario.segments, remaining, scenario.graph, file);

  const toml::node& planners_node = reader.require("planners");
  const toml::array& planners = reader.array(planners_node, "planners");
  for (std::size_t i = 0; i < planners.size(); ++i) {
    const toml::table* table = planners[i].as_table();
    if (!table) {
      reader.fail(planners[i], indexed("planners", i), "must be a table ([[planners]])");
    }
    PlannerSpec spec = read_planner(*table, indexed("planners", i), file, registry);
    for (const PlannerSpec& other : scenario.planners) {
      if (other.label == spec.label) {
        throw InputError(file.string(), fmt::format("line {} ({}.label)", spec.line, indexed("planners", i)),
                         "planner label '" + spec.label + "' is used twice (give one a different label)");
      }
    }
    scenario.planners.push_back(std::move(spec));
  }

  if (const toml::node* baseline = reader.get("baseline")) {
    scenario.baseline = reader.text(*baseline, "baseline");
    const bool known = std::any_of(scenario.planners.begin(), scenario.planners.end(),
                                   [&](const PlannerSpec& p) { return p.label == scenario.baseline; });
    if (!known && !scenario.baseline.empty()) {
      reader.fail(*baseline, "baseline", "no planner is labelled '" + scenario.baseline + "'");
    }
  } else if (std::any_of(scenario.planners.begin(), scenario.planners.end(),
                         [](const PlannerSpec& p) { return p.label == "shortest-path"; })) {
    scenario.baseline = "shortest-path";
  }

  if (const toml::node* fusion = reader.get("fusion")) {
    if (!fusion->is_table()) {
      reader.fail(*fusion, "fusion", "must be a table ([fusion])");
    }
    TableReader fusion_reader(*fusion->as_table(), "fusion", file);
    if (const toml::node* floor = fusion_reader.get("likelihood_floor")) {
      scenario.fusion.likelihood_floor = fusion_reader.number(*floor, "likelihood_floor");
      if (!(scenario.fusion.likelihood_floor > 0 && scenario.fusion.likelihood_floor < 1)) {
        fusion_reader.fail(*floor, "likelihood_floor", "must lie in (0, 1)");
      }
    }
    fusion_reader.finish();
  }
  reader.finish();
  return scenario;
}

Scenario load_scenario(const fs::path& file, const PlannerRegistry& registry) {
  return parse_scenario(read_file(file), file, registry);
}

std::string resolved_scenario_json(const Scenario& scenario) {
  using json = nlohmann::ordered_json;
  const Graph& graph = scenario.graph;
  const auto ids = [&](const std::vector<VertexIndex>& vertices) {
    json list = json::array();
    for (VertexIndex v : vertices) {
      list.push_back(graph.vertex(v).id);
    }
    return list;
  };
  json document;
  document["name"] = scenario.name;
  document["description"] = scenario.description;
  document["file"] = scenario.file.string();
  document["sha256"] = sha256_bytes(scenario.text);
  document["seed"] = scenario.seed;
  document["runs"] = scenario.runs;
  document["taus"] = scenario.taus;
  document["world"] = world_model_name(scenario.world);
  document["images"] = image_draw_name(scenario.images);
  document["step_cap"] = scenario.step_cap;
  document["speed"] = scenario.speed;
  document["records"] = records_mode_name(scenario.records);
  document["map"] = scenario.map_source;
  document["vertices"] = graph.vertex_count();
  document["starts"] = ids(scenario.starts);
  document["exits"] = ids(graph.exits());
  json segments = json::array();
  for (const SegmentSpec& segment : scenario.segments) {
    segments.push_back({{"name", segment.name}, {"vertices", ids(segment.vertices)}, {"scenes", segment.scenes}});
  }
  document["segments"] = segments;
  json planners = json::array();
  for (const PlannerSpec& planner : scenario.planners) {
    json modalities = json::array();
    for (const Modality& modality : planner.modalities) {
      modalities.push_back(modality.name());
    }
    json parameters = json::object();
    for (const auto& [key, value] : planner.parameters.as_text()) {
      parameters[key] = value;
    }
    planners.push_back(
        {{"label", planner.label}, {"planner", planner.name}, {"parameters", parameters}, {"modalities", modalities}});
  }
  document["planners"] = planners;
  document["baseline"] = scenario.baseline;
  document["fusion"] = {{"likelihood_floor", scenario.fusion.likelihood_floor}, {"prior", "uniform"}};
  return document.dump();
}

} // namespace hazsim
