#pragma once
// Reading exported tables back in tests: a small RFC 4180 CSV reader and SQLite queries.
// Header-only (the test CMakeLists globs *_test.cpp).

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>
#include <string>
#include <vector>

namespace hazsim::testing {

using Rows = std::vector<std::vector<std::string>>;

//! The rows of a CSV text: fields split at commas outside double quotes, "" inside quotes one quote.
inline Rows parse_csv(const std::string& text) {
  Rows rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
    } else if (c == '\n') {
      row.push_back(std::move(field));
      field.clear();
      rows.push_back(std::move(row));
      row.clear();
    } else {
      field += c;
    }
  }
  EXPECT_TRUE(field.empty() && row.empty() && !quoted) << "the CSV text does not end with a line break";
  return rows;
}

//! Calls row(statement) for every row of `sql` on the database `file` (opened read-only), after
//! the statements `setup` (e.g. an ATTACH) on the same connection.
template <class Row>
void for_each_row(const std::filesystem::path& file, const std::string& sql, Row row, const std::string& setup = "") {
  sqlite3* database = nullptr;
  const int opened = sqlite3_open_v2(file.c_str(), &database, SQLITE_OPEN_READONLY, nullptr);
  ASSERT_EQ(opened, SQLITE_OK) << file << ": " << sqlite3_errmsg(database);
  if (!setup.empty()) {
    ASSERT_EQ(sqlite3_exec(database, setup.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(database);
  }
  sqlite3_stmt* statement = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(database, sql.c_str(), -1, &statement, nullptr), SQLITE_OK) << sqlite3_errmsg(database);
  int status = SQLITE_ROW;
  while ((status = sqlite3_step(statement)) == SQLITE_ROW) {
    row(statement);
  }
  EXPECT_EQ(status, SQLITE_DONE) << sqlite3_errmsg(database);
  sqlite3_finalize(statement);
  sqlite3_close(database);
}

//! Every row of `sql` as text ("NULL" for a NULL), after `setup`.
inline Rows query(const std::filesystem::path& file, const std::string& sql, const std::string& setup = "") {
  Rows rows;
  for_each_row(file, sql, [&](sqlite3_stmt* statement) {
    std::vector<std::string> row;
    for (int c = 0; c < sqlite3_column_count(statement); ++c) {
      const unsigned char* text = sqlite3_column_text(statement, c);
      row.emplace_back(text ? reinterpret_cast<const char*>(text) : "NULL");
    }
    rows.push_back(std::move(row));
  }, setup);
  return rows;
}

//! The first column of every row of `sql` as the double SQLite holds.
inline std::vector<double> query_doubles(const std::filesystem::path& file, const std::string& sql) {
  std::vector<double> values;
  for_each_row(file, sql, [&](sqlite3_stmt* statement) { values.push_back(sqlite3_column_double(statement, 0)); });
  return values;
}

} // namespace hazsim::testing
