// The authors' school graph: two text files of a title line, a column line and whitespace-separated
// rows (map_formats.hpp). Part of map_formats.hpp's interface, kept apart from the node-link JSON.

#include "hazsim/map/map_formats.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::istringstream stream(line);
  std::vector<std::string> fields;
  for (std::string field; stream >> field;) {
    fields.push_back(field);
  }
  return fields;
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text;
}

std::string line_place(std::size_t line) { return "line " + std::to_string(line); }

std::optional<long long> parse_integer(const std::string& field) {
  long long value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) {
    return std::nullopt;
  }
  return value;
}

std::optional<double> parse_real(const std::string& field) {
  double value = 0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (error != std::errc() || end != field.data() + field.size()) {
    return std::nullopt;
  }
  return value;
}

// The rows of an authors' file after its title and column lines, with their line numbers.
struct TextTable {
  std::vector<std::pair<std::size_t, std::vector<std::string>>> rows;
};

TextTable read_text_table(const fs::path& file, const std::vector<std::string>& columns) {
  std::istringstream stream(read_file(file));
  TextTable table;
  std::size_t number = 0;
  bool seen_title = false;
  bool seen_columns = false;
  for (std::string line; std::getline(stream, line);) {
    ++number;
    std::vector<std::string> fields = split_fields(line);
    if (fields.empty()) {
      continue;
    }
    if (!seen_title) {
      seen_title = true; // e.g. "SS-2 0-0 BL Gazebo": a free-text title
      continue;
    }
    if (!seen_columns) {
      std::vector<std::string> wanted;
      for (const std::string& column : columns) {
        wanted.push_back(lower(column));
      }
      std::vector<std::string> got;
      for (const std::string& field : fields) {
        got.push_back(lower(field));
      }
      if (got != wanted) {
        throw InputError(file.string(), line_place(number),
                         fmt::format("expected the column line '{}'", fmt::join(columns, " ")));
      }
      seen_columns = true;
      continue;
    }
    if (fields.size() != columns.size()) {
      throw InputError(file.string(), line_place(number),
                       "expected " + std::to_string(columns.size()) + " fields, found " + std::to_string(fields.size()));
    }
    table.rows.emplace_back(number, std::move(fields));
  }
  if (!seen_columns) {
    throw InputError(file.string(), "", "empty or truncated: no title and column lines");
  }
  return table;
}

std::string integer_field(const fs::path& file, std::size_t line, const std::string& field, const char* what) {
  const auto value = parse_integer(field);
  if (!value) {
    throw InputError(file.string(), line_place(line), std::string(what) + " '" + field + "' is not an integer");
  }
  return std::to_string(*value);
}

double real_field(const fs::path& file, std::size_t line, const std::string& field, const char* what) {
  const auto value = parse_real(field);
  if (!value) {
    throw InputError(file.string(), line_place(line), std::string(what) + " '" + field + "' is not a number");
  }
  if (!std::isfinite(*value)) {
    throw InputError(file.string(), line_place(line), std::string(what) + " is not finite");
  }
  return *value;
}

} // namespace

Graph read_authors_graph(const fs::path& vertices_file, const fs::path& edges_file) {
  GraphBuilder builder(vertices_file.string(), /*directed=*/false);
  for (const auto& [line, fields] : read_text_table(vertices_file, {"ID", "X", "Y"}).rows) {
    Vertex vertex;
    vertex.id = integer_field(vertices_file, line, fields[0], "vertex id");
    vertex.integer_id = true;
    vertex.has_position = true;
    vertex.x = real_field(vertices_file, line, fields[1], "x");
    vertex.y = real_field(vertices_file, line, fields[2], "y");
    builder.add_vertex(std::move(vertex), line_place(line));
  }
  GraphBuilder edges(edges_file.string(), std::move(builder).build());
  std::unordered_map<std::string, std::size_t> line_of_edge_id;
  for (const auto& [line, fields] : read_text_table(edges_file, {"ID", "v1", "v2"}).rows) {
    const std::string edge_id = integer_field(edges_file, line, fields[0], "edge id");
    if (const auto [where, inserted] = line_of_edge_id.emplace(edge_id, line); !inserted) {
      throw InputError(edges_file.string(), line_place(line),
                       "duplicate edge id " + edge_id + " (first on line " + std::to_string(where->second) + ")");
    }
    edges.add_link(integer_field(edges_file, line, fields[1], "v1"), integer_field(edges_file, line, fields[2], "v2"),
                   std::nullopt, line_place(line));
  }
  return std::move(edges).build();
}

fs::path authors_edges_file(const fs::path& vertices_file) {
  std::string name = vertices_file.filename().string();
  const auto at = name.find("VGraph");
  if (at == std::string::npos) {
    throw InputError(vertices_file.string(), "",
                     "not a node-link .json map, and not an authors' vertex file (its name has no 'VGraph' to "
                     "find the edge file by); give the edge file explicitly");
  }
  name.replace(at, 6, "EGraph");
  return vertices_file.parent_path() / name;
}

} // namespace hazsim
