#pragma once
//! \file comparisons.hpp
//! The paired comparisons a sweep decides sequentially (docs/semantics.md §6.5), as the scenario
//! key `compare` (or `hazsim sweep --compare`) lists them: "A=B", the cells of A against those of
//! B at every τ (A and B cell references, cell_reference.hpp), or "baseline", every cell against
//! its baseline cell.

#include "hazsim/scenario/cell_reference.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! The entry of `compare` that stands for every cell against its baseline.
inline constexpr std::string_view kCompareWithBaseline = "baseline";

//! One entry resolved against the scenario's planners: the two sides, or neither for "baseline";
//! the problem in words when it resolves to no comparison (the caller says where it was written).
struct ResolvedComparison {
  std::optional<CellReference> cell;
  std::optional<CellReference> against;
  std::string problem;
  bool with_baseline() const { return !cell && problem.empty(); }
};
ResolvedComparison resolve_comparison(const std::vector<PlannerSpec>& planners, std::string_view text);

//! The problem with the entries taken together, "" when there is none: each must resolve, and
//! a cell may be the left side of one "A=B" only (its paired counts are kept against one other
//! cell; write the second as B=A). `index` is set to the entry the problem is with.
std::string comparisons_problem(const std::vector<PlannerSpec>& planners, const std::vector<std::string>& texts,
                                std::size_t& index);

//! Sets `scenario.comparisons` to `texts`: a UsageError naming `option` when they do not resolve.
void override_comparisons(Scenario& scenario, const std::vector<std::string>& texts, std::string_view option);

} // namespace hazsim
