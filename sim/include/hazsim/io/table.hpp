#pragma once
//! \file table.hpp
//! A table declared once — its name, its rows, and per column a name, a type and a function that
//! gives the value of a row — from which every form hazsim writes is rendered: CSV
//! (io/table_csv.hpp), aligned text and Markdown for people (io/table_text.hpp), an HDF5 group
//! (io/table_h5.hpp) and an SQLite table (results/export_sqlite.hpp). A column also says how people
//! read it (its heading, how a value is shown: "47.5" for a rate of 0.475) and whether it is for
//! people at all; the machine forms always hold every column, each value exactly.
//! A table refers to the data it was made from, which must outlive it.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace hazsim {

enum class ExportType { integer, real, text };

//! A field: NULL, an integer, a real or text.
using ExportValue = std::variant<std::monostate, std::int64_t, double, std::string>;

//! How a value is shown to people.
using ShowValue = std::function<std::string(const ExportValue&)>;

struct ExportColumn {
  std::string name;                 //!< the machine name: CSV header, SQL column, HDF5 dataset
  ExportType type = ExportType::integer;
  bool nullable = false;            //!< may hold NULL (an empty CSV field, SQL NULL, a masked HDF5 entry)
  std::function<ExportValue(std::size_t row)> value;
  std::string title;                //!< the heading in text and Markdown; empty: the name
  ShowValue show;                   //!< empty: show_plainly
  bool for_people = true;           //!< false: CSV, HDF5 and SQLite only

  //! The same column with another heading, way of showing, or kept from people's tables.
  ExportColumn titled(std::string heading) const;
  ExportColumn shown(ShowValue how) const;
  ExportColumn for_machines_only() const;

  const std::string& heading() const { return title.empty() ? name : title; }
  std::string shown_value(std::size_t row) const;
};

struct ExportTable {
  std::string name;
  std::size_t rows = 0;
  std::vector<ExportColumn> columns;
  std::vector<std::string> key; //!< the columns that identify a row (SQLite's PRIMARY KEY)
};

ExportColumn integer_column(std::string name, std::function<std::int64_t(std::size_t)> value);
ExportColumn real_column(std::string name, std::function<double(std::size_t)> value);
ExportColumn text_column(std::string name, std::function<std::string(std::size_t)> value);
//! A column whose rows may hold no value (NULL).
ExportColumn optional_real_column(std::string name, std::function<std::optional<double>(std::size_t)> value);
ExportColumn optional_integer_column(std::string name, std::function<std::optional<std::int64_t>(std::size_t)> value);

//! Integers in decimal, reals as {:.4g}, text as it is, NULL as "—".
std::string show_plainly(const ExportValue& value);
//! Reals with `digits` decimals ("1.24").
ShowValue fixed(int digits);
//! A fraction as a percentage with `digits` decimals ("47.5" for 0.475).
ShowValue percent(int digits);
//! A difference of fractions in signed points with `digits` decimals ("+1.9" for 0.019).
ShowValue signed_points(int digits);

} // namespace hazsim
