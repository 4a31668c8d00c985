#pragma once
//! \file baseline.hpp
//! The baseline every cell of a sweep is compared with, as the scenario key `baseline` (or a
//! command's `--baseline`) names it: "LABEL", that planner's first modality, or "LABEL/MODALITY",
//! any modality it runs (docs/semantics.md §6.1). The baseline cell of a cell is that planner and
//! modality at the cell's τ.

#include "hazsim/scenario/scenario.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

struct BaselineReference {
  std::string label;
  std::string modality;
};

//! `text` resolved against the scenario's planners; the problem in words when it names no planner
//! or a modality its planner does not run (the caller says where it was written).
struct ResolvedBaseline {
  std::optional<BaselineReference> reference;
  std::string problem;
};
ResolvedBaseline resolve_baseline(const std::vector<PlannerSpec>& planners, std::string_view text);

//! Sets `scenario.baseline` to `text` ("" for none): a UsageError naming `option` when it resolves
//! to no cell.
void override_baseline(Scenario& scenario, const std::string& text, std::string_view option);

} // namespace hazsim
