#include "hazsim/results/export_sqlite.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/atomic_file.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sqlite3.h>

#include <memory>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

struct CloseDatabase {
  void operator()(sqlite3* database) const { sqlite3_close(database); }
};
struct FinalizeStatement {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};
using Database = std::unique_ptr<sqlite3, CloseDatabase>;
using Statement = std::unique_ptr<sqlite3_stmt, FinalizeStatement>;

std::string quoted(const std::string& identifier) { return "\"" + identifier + "\""; }

std::string_view sql_type(ExportType type) {
  switch (type) {
  case ExportType::integer: return "INTEGER";
  case ExportType::real: return "REAL";
  case ExportType::text: return "TEXT";
  }
  return "";
}

std::string create_statement(const ExportTable& table) {
  std::vector<std::string> parts;
  for (const ExportColumn& column : table.columns) {
    parts.push_back(fmt::format("{} {}{}", quoted(column.name), sql_type(column.type), column.nullable ? "" : " NOT NULL"));
  }
  if (!table.key.empty()) {
    std::vector<std::string> key;
    for (const std::string& name : table.key) {
      key.push_back(quoted(name));
    }
    parts.push_back(fmt::format("PRIMARY KEY ({})", fmt::join(key, ", ")));
  }
  return fmt::format("CREATE TABLE {} ({})", quoted(table.name), fmt::join(parts, ", "));
}

class Writer {
public:
  Writer(const fs::path& file, std::string destination) : destination_(std::move(destination)) {
    sqlite3* opened = nullptr;
    const int status = sqlite3_open_v2(file.c_str(), &opened, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
    database_.reset(opened); // closed even when opening failed, as SQLite asks
    check(status, "cannot create the database");
  }

  void execute(const std::string& sql) { check(sqlite3_exec(database_.get(), sql.c_str(), nullptr, nullptr, nullptr), sql); }

  void insert_rows(const ExportTable& table) {
    std::vector<std::string> marks(table.columns.size(), "?");
    const std::string sql = fmt::format("INSERT INTO {} VALUES ({})", quoted(table.name), fmt::join(marks, ", "));
    sqlite3_stmt* prepared = nullptr;
    check(sqlite3_prepare_v2(database_.get(), sql.c_str(), -1, &prepared, nullptr), sql);
    const Statement statement(prepared);
    for (std::size_t row = 0; row < table.rows; ++row) {
      for (std::size_t c = 0; c < table.columns.size(); ++c) {
        bind(statement.get(), static_cast<int>(c + 1), table.columns[c].value(row));
      }
      check(sqlite3_step(statement.get()), "inserting into " + table.name, SQLITE_DONE);
      check(sqlite3_reset(statement.get()), "inserting into " + table.name);
    }
  }

private:
  void bind(sqlite3_stmt* statement, int index, const ExportValue& value) {
    int status = SQLITE_OK;
    if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      status = sqlite3_bind_int64(statement, index, *integer);
    } else if (const auto* real = std::get_if<double>(&value)) {
      status = sqlite3_bind_double(statement, index, *real);
    } else if (const auto* text = std::get_if<std::string>(&value)) {
      // Transient: SQLite copies the text, which need not outlive the call.
      status = sqlite3_bind_text(statement, index, text->data(), static_cast<int>(text->size()), SQLITE_TRANSIENT);
    } else {
      status = sqlite3_bind_null(statement, index);
    }
    check(status, "binding a value");
  }

  void check(int status, const std::string& what, int expected = SQLITE_OK) const {
    if (status != expected) {
      throw InputError(destination_, "", fmt::format("SQLite: {}: {}", what, sqlite3_errmsg(database_.get())));
    }
  }

  Database database_;
  std::string destination_;
};

} // namespace

void write_export_sqlite(const fs::path& destination, const std::vector<const ExportTable*>& tables) {
  AtomicFile output(destination);
  {
    Writer writer(output.temporary_path(), destination.string());
    // The temporary file is renamed only when whole, so SQLite needs no journal of its own, and
    // AtomicFile fsyncs it.
    writer.execute("PRAGMA journal_mode = OFF");
    writer.execute("PRAGMA synchronous = OFF");
    writer.execute("BEGIN");
    for (const ExportTable* table : tables) {
      writer.execute(create_statement(*table));
      writer.insert_rows(*table);
    }
    writer.execute("COMMIT");
  } // closed before the rename
  output.commit();
}

} // namespace hazsim
