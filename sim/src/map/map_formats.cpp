#include "hazsim/map/map_formats.hpp"

#include "hazsim/map/igraph_pickle.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/map/map_file.hpp"
#include "json_member_stream.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <functional>
#include <sstream>

namespace hazsim {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// ---------------------------------------------------------------- node-link JSON

std::string json_type_name(const json& value) { return value.type_name(); }

// "line 3, column 9" for a byte offset of the text.
std::string text_position(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Runs a SAX parse, turning nlohmann's syntax errors into InputErrors that name the line and
// column; `text` gives the whole text, read only when there is an error to place.
template <class Parse>
void parse_json_events(Parse parse, const std::string& origin, const std::function<std::string()>& whole_text) {
  try {
    parse();
  } catch (const json::out_of_range& error) {
    // "number overflow parsing '1e999'": nlohmann gives no position, but names the literal.
    const std::string message = error.what();
    const auto open = message.find('\'');
    const auto close = message.rfind('\'');
    if (open != std::string::npos && close > open + 1) {
      const std::string text = whole_text();
      const std::string literal = message.substr(open + 1, close - open - 1);
      const auto at = text.find(literal);
      throw InputError(origin, at == std::string::npos ? "" : text_position(text, at),
                       "number " + literal + " is not finite (it overflows a double)");
    }
    throw InputError(origin, "", "a number is out of range");
  } catch (const json::parse_error& error) {
    const std::string text = whole_text();
    const std::string message = error.what();
    // error.byte is one past the character that failed.
    const std::size_t at = std::min<std::size_t>(error.byte == 0 ? 0 : error.byte - 1, text.size());
    const bool non_finite = text.compare(at, 3, "NaN") == 0 || text.compare(at, 8, "Infinity") == 0;
    const std::string place = text_position(text, at);
    if (non_finite) {
      throw InputError(origin, place, "non-finite number (NaN and Infinity are not JSON)");
    }
    const auto colon = message.find(": ", message.find("parse error"));
    throw InputError(origin, place, "invalid JSON: " + (colon == std::string::npos ? message : message.substr(colon + 2)));
  }
}

// Checks that an object has only the known keys.
void require_known_keys(const json& object, std::initializer_list<std::string_view> known, const std::string& origin,
                        const std::string& place, std::string_view what) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw InputError(origin, place, fmt::format("unknown {} '{}' (known: {})", what, key, fmt::join(known, ", ")));
    }
  }
}

std::string id_text(const json& value, const std::string& origin, const std::string& place, const char* what,
                    bool* integer = nullptr) {
  if (value.is_number_integer()) {
    if (integer) {
      *integer = true;
    }
    return value.is_number_unsigned() ? std::to_string(value.get<std::uint64_t>())
                                      : std::to_string(value.get<std::int64_t>());
  }
  if (value.is_string()) {
    if (integer) {
      *integer = false;
    }
    return value.get<std::string>();
  }
  throw InputError(origin, place, std::string(what) + " must be an integer or a string, not " + json_type_name(value));
}

double finite_number(const json& value, const std::string& origin, const std::string& place, const char* what) {
  if (!value.is_number()) {
    throw InputError(origin, place, std::string(what) + " must be a number, not " + json_type_name(value));
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) {
    throw InputError(origin, place, std::string(what) + " is not finite");
  }
  return number;
}

Vertex node_from_json(const json& node, const std::string& origin, const std::string& place) {
  if (!node.is_object()) {
    throw InputError(origin, place, "a node must be an object, not " + json_type_name(node));
  }
  require_known_keys(node, {"id", "x", "y", "floor", "room", "exit"}, origin, place, "node attribute");
  if (!node.contains("id")) {
    throw InputError(origin, place, "node without 'id'");
  }
  Vertex vertex;
  vertex.id = id_text(node["id"], origin, place, "id", &vertex.integer_id);
  const std::string named = place + " (id " + vertex.id + ")";
  if (node.contains("x") != node.contains("y")) {
    throw InputError(origin, named, "has only one of 'x' and 'y'");
  }
  if (node.contains("x")) {
    vertex.has_position = true;
    vertex.x = finite_number(node["x"], origin, named, "x");
    vertex.y = finite_number(node["y"], origin, named, "y");
  }
  if (node.contains("floor")) {
    if (!node["floor"].is_number_integer()) {
      throw InputError(origin, named, "floor must be an integer");
    }
    vertex.floor = node["floor"].get<int>();
  }
  if (node.contains("room")) {
    if (!node["room"].is_string()) {
      throw InputError(origin, named, "room must be a string");
    }
    vertex.room = node["room"].get<std::string>();
  }
  if (node.contains("exit")) {
    if (!node["exit"].is_boolean()) {
      throw InputError(origin, named, "exit must be true or false");
    }
    vertex.exit = node["exit"].get<bool>();
  }
  return vertex;
}

bool optional_flag(const json& document, const char* key, bool fallback, const std::string& origin) {
  if (!document.contains(key)) {
    return fallback;
  }
  if (!document[key].is_boolean()) {
    throw InputError(origin, key, "must be true or false");
  }
  return document[key].get<bool>();
}

void add_link_element(GraphBuilder& builder, const json& link, const std::string& origin, const std::string& place) {
  if (!link.is_object()) {
    throw InputError(origin, place, "a link must be an object, not " + json_type_name(link));
  }
  require_known_keys(link, {"source", "target", "length", "time", "kind"}, origin, place, "link attribute");
  if (!link.contains("source") || !link.contains("target")) {
    throw InputError(origin, place, "a link needs 'source' and 'target'");
  }
  LinkTraits traits;
  for (const char* key : {"length", "time"}) {
    if (link.contains(key)) {
      if (!link[key].is_number()) {
        throw InputError(origin, place, fmt::format("{} must be a number, not {}", key, json_type_name(link[key])));
      }
      (key == std::string_view("length") ? traits.length : traits.time) = link[key].get<double>();
    }
  }
  if (link.contains("kind")) {
    const auto kind = link["kind"].is_string() ? link_kind_named(link["kind"].get<std::string>()) : std::nullopt;
    if (!kind) {
      throw InputError(origin, place, fmt::format("kind must be {}, not {}", kLinkKindChoices, link["kind"].dump()));
    }
    traits.kind = *kind;
  }
  builder.add_link(id_text(link["source"], origin, place, "source"), id_text(link["target"], origin, place, "target"),
                   traits, place);
}

// Reads a node-link map from SAX events, one node or link at a time, into a GraphBuilder. Errors are
// reported in the order json::parse and a whole-document check would find them (syntax, then the
// top level, then the nodes, then the links), whatever order the members come in: the first
// problem of each kind is kept until the document has ended.
class NodeLinkReader {
public:
  explicit NodeLinkReader(std::string origin)
      : origin_(std::move(origin)), builder_(origin_, false),
        stream_({"nodes", "links", "edges"},
                [this](const std::string& key, std::size_t index, json&& element) { take(key, index, std::move(element)); }) {}

  detail::JsonMemberStream& events() { return stream_; }

  Graph finish() && {
    const json& document = stream_.document();
    if (!document.is_object()) {
      throw InputError(origin_, "", "a node-link map is a JSON object, not " + json_type_name(document));
    }
    if (!stream_.repeated_key().empty()) {
      throw InputError(origin_, stream_.repeated_key(), "given twice");
    }
    require_known_keys(document, {"directed", "multigraph", "graph", "nodes", "links", "edges"}, origin_, "", "key");
    if (optional_flag(document, "multigraph", false, origin_)) {
      throw InputError(origin_, "multigraph", "multigraphs are not supported (parallel links have no meaning here)");
    }
    if (document.contains("graph") && !document["graph"].is_object()) {
      throw InputError(origin_, "graph", "must be an object");
    }
    if (document.contains("links") && document.contains("edges")) {
      throw InputError(origin_, "", "both 'links' and 'edges' are given");
    }
    const char* link_key = document.contains("edges") ? "edges" : "links";
    if (!document.contains("nodes") || !document["nodes"].is_array()) {
      throw InputError(origin_, "nodes", "missing or not an array");
    }
    if (!document.contains(link_key) || !document[link_key].is_array()) {
      throw InputError(origin_, "links", "missing or not an array");
    }
    const bool directed = optional_flag(document, "directed", false, origin_);
    if (node_error_) {
      std::rethrow_exception(node_error_);
    }
    if (link_error_) {
      std::rethrow_exception(link_error_);
    }
    builder_.set_directed(directed);
    for (const auto& [place, link] : waiting_links_) {
      add_link_element(builder_, link, origin_, place);
    }
    waiting_links_.clear();
    return std::move(builder_).build();
  }

private:
  void take(const std::string& key, std::size_t index, json&& element) {
    const std::string place = key + "[" + std::to_string(index) + "]";
    if (key == "nodes") {
      if (node_error_) {
        return;
      }
      try {
        builder_.add_vertex(node_from_json(element, origin_, place), place);
      } catch (const InputError&) {
        node_error_ = std::current_exception();
      }
      return;
    }
    // A link is added at once when the nodes and "directed" have been read (as NetworkX writes
    // them: first), else it waits for the end of the document.
    const json& document = stream_.document();
    if (!document.contains("nodes") || !document.contains("directed")) {
      waiting_links_.emplace_back(place, std::move(element));
      return;
    }
    if (node_error_ || link_error_) {
      return;
    }
    try {
      builder_.set_directed(document["directed"].is_boolean() && document["directed"].get<bool>());
      add_link_element(builder_, element, origin_, place);
    } catch (const InputError&) {
      link_error_ = std::current_exception();
    }
  }

  std::string origin_;
  GraphBuilder builder_;
  detail::JsonMemberStream stream_;
  std::exception_ptr node_error_, link_error_;
  std::vector<std::pair<std::string, json>> waiting_links_;
};

} // namespace

Graph parse_node_link(const std::string& text, const std::string& origin) {
  NodeLinkReader reader(origin);
  parse_json_events([&] { json::sax_parse(text, &reader.events()); }, origin, [&] { return text; });
  return std::move(reader).finish();
}

Graph read_node_link(const fs::path& file) {
  std::ifstream input = open_input(file);
  NodeLinkReader reader(file.string());
  parse_json_events([&] { json::sax_parse(input, &reader.events()); }, file.string(), [&] { return read_file(file); });
  return std::move(reader).finish();
}

namespace {

// `text` (nlohmann's dump(1) of one value) with `depth` more spaces after each line break, so that
// a value dumped alone reads as if dumped inside the whole document.
void put_indented(std::ostream& out, const std::string& text, int depth) {
  const std::string indent(static_cast<std::size_t>(depth), ' ');
  std::size_t from = 0;
  for (std::size_t at = text.find('\n'); at != std::string::npos; at = text.find('\n', from)) {
    out.write(text.data() + from, static_cast<std::streamsize>(at + 1 - from));
    out << indent;
    from = at + 1;
  }
  out.write(text.data() + from, static_cast<std::streamsize>(text.size() - from));
}

// One node or link at a time: the same bytes as dump(1) of the whole document, without building it.
void put_node_link(std::ostream& out, const Graph& graph, const std::string& name) {
  using ordered = nlohmann::ordered_json;
  const auto id_value = [&](VertexIndex v) {
    const Vertex& vertex = graph.vertex(v);
    return vertex.integer_id ? ordered(std::stoll(vertex.id)) : ordered(vertex.id);
  };
  ordered header = ordered::object();
  if (!name.empty()) {
    header["name"] = name;
  }
  out << "{\n \"directed\": " << (graph.directed() ? "true" : "false") << ",\n \"multigraph\": false,\n \"graph\": ";
  put_indented(out, header.dump(1), 1);
  const auto put_array = [&](const char* key, std::size_t count, const auto& element) {
    out << ",\n \"" << key << "\": ";
    if (count == 0) {
      out << "[]";
      return;
    }
    out << "[";
    for (std::size_t i = 0; i < count; ++i) {
      out << (i ? ",\n  " : "\n  ");
      put_indented(out, element(i).dump(1), 2);
    }
    out << "\n ]";
  };
  put_array("nodes", graph.vertex_count(), [&](std::size_t v) {
    const Vertex& vertex = graph.vertex(static_cast<VertexIndex>(v));
    ordered node;
    node["id"] = id_value(static_cast<VertexIndex>(v));
    if (vertex.has_position) {
      node["x"] = vertex.x;
      node["y"] = vertex.y;
    }
    if (vertex.floor) {
      node["floor"] = *vertex.floor;
    }
    if (!vertex.room.empty()) {
      node["room"] = vertex.room;
    }
    if (vertex.exit) {
      node["exit"] = true;
    }
    return node;
  });
  const auto& links = graph.links();
  put_array("links", links.size(), [&](std::size_t l) {
    ordered entry;
    entry["source"] = id_value(links[l].source);
    entry["target"] = id_value(links[l].target);
    if (links[l].length) {
      entry["length"] = *links[l].length;
    }
    if (links[l].time) {
      entry["time"] = *links[l].time;
    }
    if (links[l].kind != LinkKind::walk) {
      entry["kind"] = link_kind_name(links[l].kind);
    }
    return entry;
  });
  out << "\n}\n";
}

} // namespace

std::string node_link_json(const Graph& graph, const std::string& name) {
  std::ostringstream out;
  put_node_link(out, graph, name);
  return std::move(out).str();
}

void write_node_link(const Graph& graph, const fs::path& file, const std::string& name) {
  AtomicFile output(file);
  {
    std::ofstream out(output.temporary_path(), std::ios::binary);
    put_node_link(out, graph, name);
    out.close();
    if (!out) {
      throw InputError(file.string(), "", "write failed");
    }
  }
  output.commit();
}

bool is_map_file_name(const fs::path& file) { return file.extension() == ".h5" || file.extension() == ".hdf5"; }

void write_map(const Graph& graph, const fs::path& file, const std::string& name) {
  if (is_map_file_name(file)) {
    write_map_file(graph, file, name);
  } else {
    write_node_link(graph, file, name);
  }
}

MapForm map_form(const fs::path& file) {
  if (file.extension() == ".json") {
    return MapForm::node_link;
  }
  if (is_map_file_name(file) || looks_like_hdf5(file)) {
    return MapForm::map_file;
  }
  if (is_pickle_name(file)) {
    return MapForm::igraph_pickle;
  }
  return MapForm::authors;
}

Graph read_map(const fs::path& file, const fs::path& edges_file) {
  switch (map_form(file)) {
  case MapForm::node_link:
    return read_node_link(file);
  case MapForm::map_file:
    return read_map_file(file);
  case MapForm::igraph_pickle:
    return read_igraph_pickle(file);
  case MapForm::authors:
    break;
  }
  return read_authors_graph(file, edges_file.empty() ? authors_edges_file(file) : edges_file);
}

} // namespace hazsim
