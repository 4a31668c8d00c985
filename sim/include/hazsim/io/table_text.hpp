#pragma once
//! \file table_text.hpp
//! A table (table.hpp) for people: aligned text for the terminal and a Markdown table for reports,
//! the columns meant for people only, each under its heading and each value shown as its column
//! says (numbers right-aligned, text left-aligned).

#include "hazsim/io/table.hpp"

#include <string>
#include <string_view>

namespace hazsim {

//! A heading line, then one line per row; columns two spaces apart; each line starts with `indent`.
std::string table_text(const ExportTable& table, std::string_view indent = "");
//! `| heading | … |`, the alignment line, then one line per row (a `|` in a value is escaped).
std::string table_markdown(const ExportTable& table);

} // namespace hazsim
