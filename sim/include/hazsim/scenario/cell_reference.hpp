#pragma once
//! \file cell_reference.hpp
//! A planner and modality named in words, as a scenario's `baseline` and `compare` keys and the
//! commands' `--baseline` and `--compare` write them: "LABEL", that planner's first modality, or
//! "LABEL/MODALITY", any modality it runs (docs/semantics.md §6.1). With a τ it is one cell.

#include "hazsim/scenario/scenario.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

struct CellReference {
  std::string label;
  std::string modality;
  std::string name() const { return label + "/" + modality; }
  bool operator==(const CellReference&) const = default;
};

//! `text` resolved against the scenario's planners; the problem in words when it names no planner
//! or a modality its planner does not run (the caller says where it was written).
struct ResolvedCellReference {
  std::optional<CellReference> reference;
  std::string problem;
};
ResolvedCellReference resolve_cell_reference(const std::vector<PlannerSpec>& planners, std::string_view text);

} // namespace hazsim
