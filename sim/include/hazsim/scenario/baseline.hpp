#pragma once
//! \file baseline.hpp
//! The baseline every cell of a sweep is compared with, as the scenario key `baseline` (or a
//! command's `--baseline`) names it (a cell reference, cell_reference.hpp; docs/semantics.md §6.1).
//! The baseline cell of a cell is that planner and modality at the cell's τ.

#include "hazsim/scenario/cell_reference.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <string>
#include <string_view>

namespace hazsim {

//! Sets `scenario.baseline` to `text` ("" for none): a UsageError naming `option` when it resolves
//! to no cell.
void override_baseline(Scenario& scenario, const std::string& text, std::string_view option);

} // namespace hazsim
