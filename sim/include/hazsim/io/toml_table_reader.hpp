#pragma once
//! \file toml_table_reader.hpp
//! Reading one TOML table (toml++) the way every hazsim configuration file is read: each key is
//! looked up by name and remembered, so that `finish()` can refuse every key that nobody read
//! (unknown keys are errors, never silently ignored; the message suggests the nearest key that was
//! read, core/nearest_name.hpp), and every problem becomes an InputError
//! "FILE: line N (path.to.key): problem". FILE is the file a node was parsed from (toml++ keeps it
//! in the node's source): a scenario merged from several files (`extends`) names each one's own.

#include "hazsim/core/enum_text.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! "a table", "an integer", … for messages.
std::string toml_type_name(const toml::node& node);
//! The line a node starts on.
int toml_line(const toml::node& node);
//! "key[i]".
std::string indexed_key(std::string_view key, std::size_t i);
//! Parses TOML text; a syntax error is an InputError with its line.
toml::table parse_toml(const std::string& text, const std::filesystem::path& file);

class TomlTableReader {
public:
  //! `path` is the table's dotted key path in messages ("" for the root, "map", "planners[1]");
  //! `file` names the table in messages unless the table itself records the file it was parsed from.
  TomlTableReader(const toml::table& table, std::string path, const std::filesystem::path& file);

  std::string key_path(std::string_view key) const;
  //! The tables of the array of tables `node` (`[[key]]`), each with its reader (path
  //! `key[i]`, under this table's path), in order: an element that is not a table is refused.
  std::vector<TomlTableReader> tables(const toml::node& node, std::string_view key) const;
  //! "line N (path.key)".
  std::string place(int line, std::string_view key) const;
  [[noreturn]] void fail(const toml::node& node, std::string_view key, const std::string& problem) const;
  [[noreturn]] void fail_at(int line, std::string_view key, const std::string& problem) const;
  int table_line() const { return toml_line(table_); }
  const std::string& file() const { return file_; }
  //! The file `node` was parsed from, or file() for a node made in memory.
  std::string file_of(const toml::node& node) const;
  const toml::table& table() const { return table_; }

  //! The node of `key`, or null; either way the key counts as read.
  const toml::node* get(std::string_view key);
  //! The node of `key`; a missing key is an error at the table's line (naming an unread key of the
  //! table that looks like a typo of it).
  const toml::node& require(std::string_view key);
  //! Marks a key read without looking at it (a key handled elsewhere).
  void accept(std::string_view key) { read_.insert(std::string(key)); }

  std::int64_t integer(const toml::node& node, std::string_view key, std::int64_t low, std::int64_t high) const;
  std::int64_t integer(std::string_view key, std::int64_t low, std::int64_t high);
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t low, std::int64_t high);
  //! An integer or a float, finite.
  double number(const toml::node& node, std::string_view key) const;
  std::string text(const toml::node& node, std::string_view key) const;
  std::string text_or(std::string_view key, std::string fallback);
  //! A string that must be one of `choices`.
  std::string choice(const toml::node& node, std::string_view key, std::initializer_list<std::string_view> choices) const;
  std::string choice(const toml::node& node, std::string_view key, const std::vector<std::string_view>& choices) const;
  //! The value of an enumeration that the node's text names (EnumText's words are the choices).
  template <class Enum> Enum choice(const toml::node& node, std::string_view key, const EnumText<Enum>& words) const {
    return *words.parse(choice(node, key, words.words()));
  }
  bool flag(const toml::node& node, std::string_view key) const;
  const toml::array& array(const toml::node& node, std::string_view key, bool allow_empty = false) const;
  //! The table a key holds ([name] or an inline table).
  const toml::table& subtable(const toml::node& node, std::string_view key) const;
  //! A vertex id: an integer (as its decimal text) or a string.
  std::string vertex_id(const toml::node& node, std::string_view key) const;

  //! Refuses every key that was not read, suggesting the nearest key that was.
  void finish() const;

private:
  const toml::table& table_;
  std::string path_;
  std::string file_;
  std::set<std::string> read_;
};

} // namespace hazsim
