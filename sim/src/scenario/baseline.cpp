#include "hazsim/scenario/baseline.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>

namespace hazsim {

void override_baseline(Scenario& scenario, const std::string& text, std::string_view option) {
  if (!text.empty()) {
    if (const ResolvedCellReference resolved = resolve_cell_reference(scenario.planners, text); !resolved.reference) {
      throw UsageError(fmt::format("{} {}: {}", option, text, resolved.problem));
    }
  }
  scenario.baseline = text;
}

} // namespace hazsim
