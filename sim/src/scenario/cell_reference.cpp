#include "hazsim/scenario/cell_reference.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace hazsim {

ResolvedCellReference resolve_cell_reference(const std::vector<PlannerSpec>& planners, std::string_view text) {
  const auto labelled = [&](std::string_view label) {
    return std::find_if(planners.begin(), planners.end(), [&](const PlannerSpec& p) { return p.label == label; });
  };
  // A label may itself hold a '/': the whole text is a label first, then LABEL/MODALITY.
  if (const auto planner = labelled(text); planner != planners.end()) {
    return {CellReference{planner->label, planner->modalities.front().name()}, ""};
  }
  const std::size_t slash = text.rfind('/');
  if (slash == std::string_view::npos) {
    return {std::nullopt, fmt::format("no planner is labelled '{}'", text)};
  }
  const std::string_view label = text.substr(0, slash), modality = text.substr(slash + 1);
  const auto planner = labelled(label);
  if (planner == planners.end()) {
    return {std::nullopt, fmt::format("no planner is labelled '{}' (give LABEL or LABEL/MODALITY)", label)};
  }
  std::vector<std::string> names;
  for (const Modality& m : planner->modalities) {
    if (m.name() == modality) {
      return {CellReference{planner->label, m.name()}, ""};
    }
    names.push_back(m.name());
  }
  return {std::nullopt, fmt::format("planner '{}' runs no modality '{}' (it runs {})", label, modality,
                                    fmt::join(names, ", "))};
}

} // namespace hazsim
