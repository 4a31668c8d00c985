#include "hazsim/io/table_text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace hazsim {

namespace {

// The width a terminal gives a UTF-8 text: one per code point ("τ", "—", "±" are one wide).
std::size_t display_width(std::string_view text) {
  return static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string padded(const std::string& text, std::size_t width, bool right) {
  const std::string fill(width - std::min(width, display_width(text)), ' ');
  return right ? fill + text : text + fill;
}

std::vector<const ExportColumn*> people_columns(const ExportTable& table) {
  std::vector<const ExportColumn*> columns;
  for (const ExportColumn& column : table.columns) {
    if (column.for_people) {
      columns.push_back(&column);
    }
  }
  return columns;
}

// Every shown value, [row][column], row 0 the headings.
std::vector<std::vector<std::string>> shown_cells(const ExportTable& table,
                                                  const std::vector<const ExportColumn*>& columns) {
  std::vector<std::vector<std::string>> cells(table.rows + 1);
  for (const ExportColumn* column : columns) {
    cells[0].push_back(column->heading());
  }
  for (std::size_t row = 0; row < table.rows; ++row) {
    for (const ExportColumn* column : columns) {
      cells[row + 1].push_back(column->shown_value(row));
    }
  }
  return cells;
}

std::string escaped(const std::string& text) {
  std::string result;
  for (char c : text) {
    if (c == '|') {
      result += '\\';
    }
    result += c;
  }
  return result;
}

} // namespace

std::string table_text(const ExportTable& table, std::string_view indent) {
  const std::vector<const ExportColumn*> columns = people_columns(table);
  const std::vector<std::vector<std::string>> cells = shown_cells(table, columns);
  std::vector<std::size_t> widths(columns.size(), 0);
  for (const auto& line : cells) {
    for (std::size_t c = 0; c < line.size(); ++c) {
      widths[c] = std::max(widths[c], display_width(line[c]));
    }
  }
  std::string text;
  for (const auto& line : cells) {
    std::string out(indent);
    for (std::size_t c = 0; c < line.size(); ++c) {
      if (c > 0) {
        out += "  ";
      }
      out += padded(line[c], widths[c], columns[c]->type != ExportType::text);
    }
    out.erase(out.find_last_not_of(' ') + 1);
    text += out + "\n";
  }
  return text;
}

std::string table_markdown(const ExportTable& table) {
  const std::vector<const ExportColumn*> columns = people_columns(table);
  const std::vector<std::vector<std::string>> cells = shown_cells(table, columns);
  std::string text;
  for (std::size_t line = 0; line < cells.size(); ++line) {
    text += "|";
    for (const std::string& cell : cells[line]) {
      text += ' '; // (not " " + …: GCC 12 warns falsely of an overlapping copy there)
      text += escaped(cell);
      text += " |";
    }
    text += "\n";
    if (line == 0) {
      text += "|";
      for (const ExportColumn* column : columns) {
        text += column->type == ExportType::text ? " --- |" : " ---: |";
      }
      text += "\n";
    }
  }
  return text;
}

} // namespace hazsim
