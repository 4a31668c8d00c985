#include "hazsim/planners/planner_metrics.hpp"

namespace hazsim {

std::optional<std::string> metric_name_refusal(std::string_view name) {
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (name.empty()) {
    return "is empty";
  }
  if (!lower(name.front())) {
    return "does not start with a lowercase letter";
  }
  for (char c : name) {
    if (!lower(c) && !digit(c) && c != '_') {
      return "is not a lowercase identifier (letters a-z, digits and '_')";
    }
  }
  return std::nullopt;
}

} // namespace hazsim
