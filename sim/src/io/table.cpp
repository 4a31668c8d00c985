#include "hazsim/io/table.hpp"

#include <fmt/format.h>

namespace hazsim {

ExportColumn ExportColumn::titled(std::string heading) const {
  ExportColumn column = *this;
  column.title = std::move(heading);
  return column;
}

ExportColumn ExportColumn::shown(ShowValue how) const {
  ExportColumn column = *this;
  column.show = std::move(how);
  return column;
}

ExportColumn ExportColumn::for_machines_only() const {
  ExportColumn column = *this;
  column.for_people = false;
  return column;
}

std::string ExportColumn::shown_value(std::size_t row) const {
  const ExportValue v = value(row);
  if (std::holds_alternative<std::monostate>(v)) {
    return "—";
  }
  return show ? show(v) : show_plainly(v);
}

namespace {

ExportColumn column_of(std::string name, ExportType type, bool nullable, std::function<ExportValue(std::size_t)> value) {
  ExportColumn column;
  column.name = std::move(name);
  column.type = type;
  column.nullable = nullable;
  column.value = std::move(value);
  return column;
}

} // namespace

ExportColumn integer_column(std::string name, std::function<std::int64_t(std::size_t)> value) {
  return column_of(std::move(name), ExportType::integer, false, [value](std::size_t row) { return ExportValue(value(row)); });
}

ExportColumn real_column(std::string name, std::function<double(std::size_t)> value) {
  return column_of(std::move(name), ExportType::real, false, [value](std::size_t row) { return ExportValue(value(row)); });
}

ExportColumn text_column(std::string name, std::function<std::string(std::size_t)> value) {
  return column_of(std::move(name), ExportType::text, false, [value](std::size_t row) { return ExportValue(value(row)); });
}

ExportColumn optional_real_column(std::string name, std::function<std::optional<double>(std::size_t)> value) {
  return column_of(std::move(name), ExportType::real, true, [value](std::size_t row) {
    const std::optional<double> v = value(row);
    return v ? ExportValue(*v) : ExportValue();
  });
}

ExportColumn optional_integer_column(std::string name, std::function<std::optional<std::int64_t>(std::size_t)> value) {
  return column_of(std::move(name), ExportType::integer, true, [value](std::size_t row) {
    const std::optional<std::int64_t> v = value(row);
    return v ? ExportValue(*v) : ExportValue();
  });
}

namespace {

struct Plain {
  std::string operator()(std::monostate) const { return "—"; }
  std::string operator()(std::int64_t v) const { return fmt::format("{}", v); }
  std::string operator()(double v) const { return fmt::format("{:.4g}", v); }
  std::string operator()(const std::string& v) const { return v; }
};

// Shows a real by `format`; anything else plainly.
ShowValue real_shown(std::function<std::string(double)> format) {
  return [format](const ExportValue& value) {
    if (const auto* real = std::get_if<double>(&value)) {
      return format(*real);
    }
    if (const auto* integer = std::get_if<std::int64_t>(&value)) {
      return format(static_cast<double>(*integer));
    }
    return show_plainly(value);
  };
}

} // namespace

std::string show_plainly(const ExportValue& value) { return std::visit(Plain{}, value); }

ShowValue fixed(int digits) {
  return real_shown([digits](double v) { return fmt::format("{:.{}f}", v, digits); });
}

ShowValue percent(int digits) {
  return real_shown([digits](double v) { return fmt::format("{:.{}f}", 100 * v, digits); });
}

ShowValue signed_points(int digits) {
  return real_shown([digits](double v) { return fmt::format("{:+.{}f}", 100 * v, digits); });
}

} // namespace hazsim
