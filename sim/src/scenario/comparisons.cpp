#include "hazsim/scenario/comparisons.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>

namespace hazsim {

ResolvedComparison resolve_comparison(const std::vector<PlannerSpec>& planners, std::string_view text) {
  if (text == kCompareWithBaseline) {
    return {};
  }
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos) {
    return {std::nullopt, std::nullopt,
            fmt::format("'{}' is no comparison: write A=B (e.g. risk-aware/VL-10=shortest-path/no-sensor) or "
                        "\"baseline\"",
                        text)};
  }
  const ResolvedCellReference cell = resolve_cell_reference(planners, text.substr(0, equals));
  const ResolvedCellReference against = resolve_cell_reference(planners, text.substr(equals + 1));
  if (!cell.reference || !against.reference) {
    return {std::nullopt, std::nullopt, fmt::format("'{}': {}", text, cell.reference ? against.problem : cell.problem)};
  }
  if (*cell.reference == *against.reference) {
    return {std::nullopt, std::nullopt, fmt::format("'{}' compares {} with itself", text, cell.reference->name())};
  }
  return {cell.reference, against.reference, ""};
}

std::string comparisons_problem(const std::vector<PlannerSpec>& planners, const std::vector<std::string>& texts,
                                std::size_t& index) {
  std::vector<ResolvedComparison> resolved;
  for (index = 0; index < texts.size(); ++index) {
    resolved.push_back(resolve_comparison(planners, texts[index]));
    const ResolvedComparison& entry = resolved.back();
    if (!entry.problem.empty()) {
      return entry.problem;
    }
    for (std::size_t earlier = 0; entry.cell && earlier + 1 < resolved.size(); ++earlier) {
      if (resolved[earlier].cell == entry.cell) {
        return fmt::format("'{}': {} is already compared with {} ('{}'); a cell is the left side of one comparison "
                           "(write this one the other way round)",
                           texts[index], entry.cell->name(), resolved[earlier].against->name(), texts[earlier]);
      }
    }
  }
  return "";
}

void override_comparisons(Scenario& scenario, const std::vector<std::string>& texts, std::string_view option) {
  std::size_t index = 0;
  if (const std::string problem = comparisons_problem(scenario.planners, texts, index); !problem.empty()) {
    throw UsageError(fmt::format("{} {}", option, problem));
  }
  scenario.comparisons = texts;
}

} // namespace hazsim
