#include "hazsim/map/map_file.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

bool integer_text(const std::string& id, std::int64_t& value) {
  const auto [end, error] = std::from_chars(id.data(), id.data() + id.size(), value);
  return error == std::errc() && end == id.data() + id.size() && std::to_string(value) == id;
}

template <class Field> std::vector<std::uint8_t> flags(const Graph& graph, Field field) {
  std::vector<std::uint8_t> out(graph.vertex_count());
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    out[v] = static_cast<std::uint8_t>(field(graph.vertex(v)) ? 1 : 0);
  }
  return out;
}

// A 0/1 dataset of exactly `count` entries.
std::vector<std::uint8_t> read_flags(const h5::Node& root, const char* name, std::size_t count) {
  std::vector<std::uint8_t> values = root.read_shaped<std::uint8_t>(name, {count});
  const auto bad = std::find_if(values.begin(), values.end(), [](std::uint8_t f) { return f > 1; });
  if (bad != values.end()) {
    root.fail(name, fmt::format("entry {} is {}, not 0 or 1", bad - values.begin(), *bad));
  }
  return values;
}

// Links in compressed rows by the source as written, each row by target.
void write_links(const h5::Node& root, const Graph& graph) {
  const std::size_t n = graph.vertex_count();
  const auto& links = graph.links();
  std::vector<std::uint32_t> order(links.size());
  std::iota(order.begin(), order.end(), 0U);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return links[a].source != links[b].source ? links[a].source < links[b].source : links[a].target < links[b].target;
  });
  std::vector<std::uint64_t> offsets(n + 1, 0);
  std::vector<std::uint32_t> targets(links.size());
  constexpr double none = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lengths(links.size());
  std::vector<double> times(links.size());
  std::vector<std::uint8_t> kinds(links.size());
  bool any_length = false;
  bool any_time = false;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const Link& link = links[order[i]];
    ++offsets[link.source + 1];
    targets[i] = link.target;
    lengths[i] = link.length.value_or(none);
    times[i] = link.time.value_or(none);
    kinds[i] = static_cast<std::uint8_t>(link.kind);
    any_length = any_length || link.length.has_value();
    any_time = any_time || link.time.has_value();
  }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  root.write<std::uint64_t>("link_offsets", offsets);
  root.write<std::uint32_t>("link_targets", targets);
  // Each optional dataset only when some link needs it, so that older maps keep their bytes.
  if (any_length) {
    root.write<double>("link_length", lengths);
  }
  if (any_time) {
    root.write<double>("link_time", times);
  }
  if (graph.has_link_kinds()) {
    root.write<std::uint8_t>("link_kind", kinds);
  }
}

} // namespace

void write_map_file(const Graph& graph, const fs::path& file, const std::string& name) {
  const std::size_t n = graph.vertex_count();
  const auto& vertices = graph.vertices();
  AtomicFile output(file);
  {
    const h5::Node root = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(root, kMapFiletype, kMapVersion);
    root.set_attribute("directed", static_cast<std::int64_t>(graph.directed() ? 1 : 0));
    root.set_attribute("name", name);
    std::vector<std::int64_t> integer_ids(n);
    bool all_integer = true;
    for (VertexIndex v = 0; v < n && all_integer; ++v) {
      all_integer = vertices[v].integer_id && integer_text(vertices[v].id, integer_ids[v]);
    }
    if (all_integer) {
      root.write<std::int64_t>("id", integer_ids);
    } else {
      std::vector<std::string> ids(n);
      std::transform(vertices.begin(), vertices.end(), ids.begin(), [](const Vertex& v) { return v.id; });
      root.write_strings("id_text", ids);
      root.write<std::uint8_t>("id_is_integer", flags(graph, [](const Vertex& v) { return v.integer_id; }));
    }
    if (std::any_of(vertices.begin(), vertices.end(), [](const Vertex& v) { return v.has_position; })) {
      std::vector<double> x(n), y(n);
      for (VertexIndex v = 0; v < n; ++v) {
        x[v] = vertices[v].has_position ? vertices[v].x : 0.0;
        y[v] = vertices[v].has_position ? vertices[v].y : 0.0;
      }
      root.write<double>("x", x);
      root.write<double>("y", y);
      root.write<std::uint8_t>("has_position", flags(graph, [](const Vertex& v) { return v.has_position; }));
    }
    if (graph.has_floors()) {
      std::vector<std::int32_t> floors(n);
      std::transform(vertices.begin(), vertices.end(), floors.begin(), [](const Vertex& v) { return v.floor.value_or(0); });
      root.write<std::int32_t>("floor", floors);
      root.write<std::uint8_t>("has_floor", flags(graph, [](const Vertex& v) { return v.floor.has_value(); }));
    }
    if (std::any_of(vertices.begin(), vertices.end(), [](const Vertex& v) { return !v.room.empty(); })) {
      std::vector<std::string> rooms(n);
      std::transform(vertices.begin(), vertices.end(), rooms.begin(), [](const Vertex& v) { return v.room; });
      root.write_strings("room", rooms);
    }
    root.write<std::uint8_t>("exit", flags(graph, [](const Vertex& v) { return v.exit; }));

    write_links(root, graph);
  }
  output.commit();
}

namespace {

// The vertex ids: `id` (every id an integer) or `id_text` with `id_is_integer`; no duplicate.
void read_ids(const h5::Node& root, std::vector<Vertex>& vertices) {
  const std::size_t n = vertices.size();
  if (root.has("id")) {
    std::vector<std::int64_t> ids = root.read_shaped<std::int64_t>("id", {n});
    for (std::size_t v = 0; v < n; ++v) {
      vertices[v].id = std::to_string(ids[v]);
      vertices[v].integer_id = true;
    }
    // Duplicates are adjacent once sorted (most maps' ids are already in order).
    if (!std::is_sorted(ids.begin(), ids.end())) {
      std::sort(ids.begin(), ids.end());
    }
    if (const auto twin = std::adjacent_find(ids.begin(), ids.end()); twin != ids.end()) {
      root.fail("id", "duplicate vertex id '" + std::to_string(*twin) + "'");
    }
    return;
  }
  if (!root.has("id_text")) {
    root.fail("id", "missing (neither 'id' nor 'id_text' is present)");
  }
  std::vector<std::string> ids = root.read_strings("id_text");
  if (ids.size() != n) {
    root.fail("id_text", fmt::format("{} ids for {} vertices", ids.size(), n));
  }
  const std::vector<std::uint8_t> integer = read_flags(root, "id_is_integer", n);
  for (std::size_t v = 0; v < n; ++v) {
    std::int64_t value = 0;
    if (ids[v].empty()) {
      root.fail("id_text", fmt::format("entry {} is an empty id", v));
    }
    if (integer[v] && !integer_text(ids[v], value)) {
      root.fail("id_text", fmt::format("entry {} ('{}') is marked an integer but is not one", v, ids[v]));
    }
    vertices[v].id = std::move(ids[v]);
    vertices[v].integer_id = integer[v] == 1;
  }
  std::vector<VertexIndex> by_id(n);
  std::iota(by_id.begin(), by_id.end(), 0U);
  std::sort(by_id.begin(), by_id.end(), [&](VertexIndex a, VertexIndex b) { return vertices[a].id < vertices[b].id; });
  for (std::size_t i = 1; i < n; ++i) {
    if (vertices[by_id[i]].id == vertices[by_id[i - 1]].id) {
      root.fail("id_text", "duplicate vertex id '" + vertices[by_id[i]].id + "'");
    }
  }
}

// Coordinates (finite, within ±kMaxMapCoordinate), floors, rooms and exit flags.
void read_vertex_attributes(const h5::Node& root, std::vector<Vertex>& vertices) {
  const std::size_t n = vertices.size();
  if (root.has("x") || root.has("y") || root.has("has_position")) {
    const std::vector<double> x = root.read_shaped<double>("x", {n});
    const std::vector<double> y = root.read_shaped<double>("y", {n});
    const std::vector<std::uint8_t> has = read_flags(root, "has_position", n);
    for (std::size_t v = 0; v < n; ++v) {
      if (!has[v]) {
        continue;
      }
      for (const auto& [name, value] : {std::pair{"x", x[v]}, std::pair{"y", y[v]}}) {
        if (!std::isfinite(value)) {
          root.fail(name, fmt::format("vertex '{}' (entry {}) has a non-finite coordinate", vertices[v].id, v));
        }
        if (std::abs(value) > kMaxMapCoordinate) {
          root.fail(name, fmt::format("vertex '{}' (entry {}) lies at {:g}, beyond ±{:g} m", vertices[v].id, v, value,
                                      kMaxMapCoordinate));
        }
      }
      vertices[v].has_position = true;
      vertices[v].x = x[v];
      vertices[v].y = y[v];
    }
  }
  if (root.has("floor") || root.has("has_floor")) {
    const std::vector<std::int32_t> floors = root.read_shaped<std::int32_t>("floor", {n});
    const std::vector<std::uint8_t> has = read_flags(root, "has_floor", n);
    for (std::size_t v = 0; v < n; ++v) {
      if (has[v]) {
        vertices[v].floor = floors[v];
      }
    }
  }
  if (root.has("room")) {
    std::vector<std::string> rooms = root.read_strings("room");
    if (rooms.size() != n) {
      root.fail("room", fmt::format("{} rooms for {} vertices", rooms.size(), n));
    }
    for (std::size_t v = 0; v < n; ++v) {
      vertices[v].room = std::move(rooms[v]);
    }
  }
  const std::vector<std::uint8_t> exits = read_flags(root, "exit", n);
  for (std::size_t v = 0; v < n; ++v) {
    vertices[v].exit = exits[v] == 1;
  }
}

// `link_length` or `link_time`: per link a given value (finite, ≥ 0, within its bound) or NaN
// (none: a derived length, a time of length / speed). Empty when the dataset is absent.
std::vector<double> read_link_measures(const h5::Node& root, const char* name, std::size_t links,
                                       std::string (*problem_of)(double)) {
  std::vector<double> values;
  if (root.has(name)) {
    values = root.read_shaped<double>(name, {links});
  }
  for (std::size_t l = 0; l < values.size(); ++l) {
    if (std::isnan(values[l])) {
      continue;
    }
    if (const std::string problem = problem_of(values[l]); !problem.empty()) {
      root.fail(name, fmt::format("entry {}: {}", l, problem));
    }
  }
  return values;
}

// `link_kind`: per link 0 (walk), 1 (stairs) or 2 (elevator); empty when absent (every link walks).
std::vector<std::uint8_t> read_link_kinds(const h5::Node& root, std::size_t links) {
  std::vector<std::uint8_t> kinds;
  if (root.has("link_kind")) {
    kinds = root.read_shaped<std::uint8_t>("link_kind", {links});
  }
  for (std::size_t l = 0; l < kinds.size(); ++l) {
    if (kinds[l] > static_cast<std::uint8_t>(LinkKind::elevator)) {
      root.fail("link_kind", fmt::format("entry {} is {}, not 0 (walk), 1 (stairs) or 2 (elevator)", l, kinds[l]));
    }
  }
  return kinds;
}

// The compressed rows: `link_offsets` from 0, never decreasing; each row strictly increasing (no
// duplicate), no self-loop, targets in range, an undirected link given once.
std::vector<Link> read_links(const h5::Node& root, const std::vector<std::uint64_t>& offsets,
                             const std::vector<Vertex>& vertices, bool directed) {
  const std::size_t n = vertices.size();
  if (offsets[0] != 0) {
    root.fail("link_offsets", fmt::format("starts at {}, not 0", offsets[0]));
  }
  for (std::size_t v = 0; v < n; ++v) {
    if (offsets[v + 1] < offsets[v]) {
      root.fail("link_offsets", fmt::format("not monotone: entry {} ({}) is below entry {} ({})", v + 1, offsets[v + 1],
                                            v, offsets[v]));
    }
  }
  std::vector<hsize_t> shape;
  const std::vector<std::uint32_t> targets = root.read<std::uint32_t>("link_targets", &shape);
  if (shape.size() != 1 || targets.size() != offsets[n]) {
    root.fail("link_targets", fmt::format("{} entries, link_offsets ends at {}", targets.size(), offsets[n]));
  }
  if (targets.size() >= std::numeric_limits<ArcIndex>::max() / 2) {
    root.fail("link_targets", "too many links");
  }
  const std::vector<double> lengths = read_link_measures(root, "link_length", targets.size(), link_length_problem);
  const std::vector<double> times = read_link_measures(root, "link_time", targets.size(), link_time_problem);
  const std::vector<std::uint8_t> kinds = read_link_kinds(root, targets.size());
  const auto row_has = [&](std::size_t row, std::uint32_t target) {
    return std::binary_search(targets.begin() + static_cast<std::ptrdiff_t>(offsets[row]),
                              targets.begin() + static_cast<std::ptrdiff_t>(offsets[row + 1]), target);
  };
  std::vector<Link> links;
  links.reserve(targets.size());
  for (std::size_t v = 0; v < n; ++v) {
    for (std::uint64_t l = offsets[v]; l < offsets[v + 1]; ++l) {
      const std::uint32_t target = targets[l];
      if (target >= n) {
        root.fail("link_targets", fmt::format("entry {} is vertex {}, out of range (the map has {})", l, target, n));
      }
      if (target == v) {
        root.fail("link_targets", fmt::format("entry {} is a self-loop at vertex '{}'", l, vertices[v].id));
      }
      if (l > offsets[v] && target <= targets[l - 1]) {
        root.fail("link_targets", fmt::format("entry {}: the row of vertex '{}' is not strictly increasing (a duplicate "
                                              "or unsorted link)", l, vertices[v].id));
      }
      const auto source = static_cast<VertexIndex>(v);
      if (!directed && target < source && row_has(target, source)) {
        root.fail("link_targets", fmt::format("entry {}: duplicate link '{}' – '{}' (an undirected link given both ways)",
                                              l, vertices[v].id, vertices[target].id));
      }
      Link link{source, target};
      if (!lengths.empty() && !std::isnan(lengths[l])) {
        link.length = lengths[l];
      }
      if (!times.empty() && !std::isnan(times[l])) {
        link.time = times[l];
      }
      if (!kinds.empty()) {
        link.kind = static_cast<LinkKind>(kinds[l]);
      }
      if (link.kind == LinkKind::elevator && !link.time) {
        root.fail("link_kind", fmt::format("entry {}: an elevator link needs a time (link_time)", l));
      }
      links.push_back(link);
    }
  }
  return links;
}

} // namespace

Graph read_map_file(const fs::path& file) {
  const h5::Node root = h5::open_layout(file, kMapFiletype, kMapVersion);
  const std::int64_t directed_flag = root.has_attribute("directed") ? root.int_attribute("directed") : -1;
  if (directed_flag != 0 && directed_flag != 1) {
    root.fail("", "attribute 'directed' missing or not 0 or 1");
  }
  const bool directed = directed_flag == 1;
  std::vector<hsize_t> shape;
  const std::vector<std::uint64_t> offsets = root.read<std::uint64_t>("link_offsets", &shape);
  if (shape.size() != 1 || offsets.size() < 2) {
    root.fail("link_offsets", "expected one entry per vertex plus one (and at least one vertex)");
  }
  const std::size_t n = offsets.size() - 1;
  if (n >= kNoVertex - 1) {
    root.fail("link_offsets", "too many vertices");
  }
  std::vector<Vertex> vertices(n);
  read_ids(root, vertices);
  read_vertex_attributes(root, vertices);
  std::vector<Link> links = read_links(root, offsets, vertices, directed);
  return Graph(std::move(vertices), std::move(links), directed);
}

bool looks_like_hdf5(const fs::path& file) {
  std::ifstream stream(file, std::ios::binary);
  char signature[8] = {};
  return stream.read(signature, sizeof signature) && std::equal(signature, signature + 8, "\x89HDF\r\n\x1a\n");
}

} // namespace hazsim
