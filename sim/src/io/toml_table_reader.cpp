#include "hazsim/io/toml_table_reader.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/nearest_name.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace hazsim {
namespace {

// The file toml++ recorded for a node or key, if any.
std::string source_file(const toml::source_region& source, const std::string& fallback) {
  return source.path ? *source.path : fallback;
}

} // namespace

std::string toml_type_name(const toml::node& node) {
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

int toml_line(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

std::string indexed_key(std::string_view key, std::size_t i) { return fmt::format("{}[{}]", key, i); }

toml::table parse_toml(const std::string& text, const std::filesystem::path& file) {
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& error) {
    throw InputError(file.string(), fmt::format("line {}", error.source().begin.line), std::string(error.description()));
  }
}

TomlTableReader::TomlTableReader(const toml::table& table, std::string path, const std::filesystem::path& file)
    : table_(table), path_(std::move(path)), file_(source_file(table.source(), file.string())) {}

std::string TomlTableReader::file_of(const toml::node& node) const { return source_file(node.source(), file_); }

std::string TomlTableReader::key_path(std::string_view key) const {
  if (key.empty() || path_.empty()) {
    return path_ + std::string(key);
  }
  return path_ + "." + std::string(key);
}

std::string TomlTableReader::place(int line, std::string_view key) const {
  return fmt::format("line {} ({})", line, key_path(key));
}

void TomlTableReader::fail(const toml::node& node, std::string_view key, const std::string& problem) const {
  throw InputError(file_of(node), place(toml_line(node), key), problem);
}

void TomlTableReader::fail_at(int line, std::string_view key, const std::string& problem) const {
  throw InputError(file_, place(line, key), problem);
}

const toml::node* TomlTableReader::get(std::string_view key) {
  read_.insert(std::string(key));
  return table_.get(key);
}

const toml::node& TomlTableReader::require(std::string_view key) {
  const toml::node* node = get(key);
  if (!node) {
    std::string problem = "missing key '" + std::string(key) + "'";
    // A key of the table that nobody asked for and that is one typo away is most likely it.
    const std::vector<std::string> wanted{std::string(key)};
    for (auto&& [name, value] : table_) {
      if (read_.count(std::string(name.str())) == 0 && nearest_name(name.str(), wanted)) {
        problem += fmt::format("; is '{}' (line {}) a typo of it?", name.str(), name.source().begin.line);
        break;
      }
    }
    fail_at(table_line(), key, problem);
  }
  return *node;
}

std::int64_t TomlTableReader::integer(const toml::node& node, std::string_view key, std::int64_t low,
                                      std::int64_t high) const {
  if (!node.is_integer()) {
    fail(node, key, "must be an integer, not " + toml_type_name(node));
  }
  const std::int64_t value = node.as_integer()->get();
  if (value < low || value > high) {
    fail(node, key, fmt::format("{} is out of range {}..{}", value, low, high));
  }
  return value;
}

std::int64_t TomlTableReader::integer(std::string_view key, std::int64_t low, std::int64_t high) {
  return integer(require(key), key, low, high);
}

std::int64_t TomlTableReader::integer_or(std::string_view key, std::int64_t fallback, std::int64_t low,
                                         std::int64_t high) {
  const toml::node* node = get(key);
  return node ? integer(*node, key, low, high) : fallback;
}

double TomlTableReader::number(const toml::node& node, std::string_view key) const {
  double value = 0;
  if (node.is_integer()) {
    value = static_cast<double>(node.as_integer()->get());
  } else if (node.is_floating_point()) {
    value = node.as_floating_point()->get();
  } else {
    fail(node, key, "must be a number, not " + toml_type_name(node));
  }
  if (!std::isfinite(value)) {
    fail(node, key, "must be finite");
  }
  return value;
}

std::string TomlTableReader::text(const toml::node& node, std::string_view key) const {
  if (!node.is_string()) {
    fail(node, key, "must be a string, not " + toml_type_name(node));
  }
  return std::string(node.as_string()->get());
}

std::string TomlTableReader::text_or(std::string_view key, std::string fallback) {
  const toml::node* node = get(key);
  return node ? text(*node, key) : fallback;
}

std::string TomlTableReader::choice(const toml::node& node, std::string_view key,
                                    std::initializer_list<std::string_view> choices) const {
  return choice(node, key, std::vector<std::string_view>(choices));
}

std::string TomlTableReader::choice(const toml::node& node, std::string_view key,
                                    const std::vector<std::string_view>& choices) const {
  const std::string value = text(node, key);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    std::string allowed;
    std::size_t i = 0;
    for (std::string_view option : choices) {
      allowed += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + fmt::format("\"{}\"", option);
      ++i;
    }
    fail(node, key, fmt::format("must be {}, not \"{}\"", allowed, value));
  }
  return value;
}

bool TomlTableReader::flag(const toml::node& node, std::string_view key) const {
  if (!node.is_boolean()) {
    fail(node, key, "must be true or false, not " + toml_type_name(node));
  }
  return node.as_boolean()->get();
}

std::vector<TomlTableReader> TomlTableReader::tables(const toml::node& node, std::string_view key) const {
  const toml::array& list = array(node, key);
  std::vector<TomlTableReader> readers;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const toml::table* table = list[i].as_table();
    if (!table) {
      fail(list[i], indexed_key(key, i), fmt::format("must be a table ([[{}]])", key_path(key)));
    }
    readers.emplace_back(*table, key_path(indexed_key(key, i)), file_);
  }
  return readers;
}

const toml::array& TomlTableReader::array(const toml::node& node, std::string_view key, bool allow_empty) const {
  const toml::array* array = node.as_array();
  if (!array) {
    fail(node, key, "must be an array, not " + toml_type_name(node));
  }
  if (!allow_empty && array->empty()) {
    fail(node, key, "must not be empty");
  }
  return *array;
}

const toml::table& TomlTableReader::subtable(const toml::node& node, std::string_view key) const {
  const toml::table* table = node.as_table();
  if (!table) {
    fail(node, key, fmt::format("must be a table ([{}])", key_path(key)));
  }
  return *table;
}

std::string TomlTableReader::vertex_id(const toml::node& node, std::string_view key) const {
  if (node.is_integer()) {
    return std::to_string(node.as_integer()->get());
  }
  if (node.is_string()) {
    return std::string(node.as_string()->get());
  }
  fail(node, key, "a vertex id must be an integer or a string, not " + toml_type_name(node));
}

void TomlTableReader::finish() const {
  const std::vector<std::string> known(read_.begin(), read_.end());
  for (auto&& [key, node] : table_) {
    const std::string name(key.str());
    if (read_.count(name) == 0) {
      throw InputError(source_file(key.source(), file_), place(static_cast<int>(key.source().begin.line), name),
                       "unknown key '" + name + "'" + did_you_mean(name, known));
    }
  }
}

} // namespace hazsim
