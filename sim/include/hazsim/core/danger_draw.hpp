#pragma once
//! \file danger_draw.hpp
//! Drawing a danger level from a PMF by the inverse of its CDF, the way every part of hazsim that
//! samples a level from a belief or a prior does (so the same uniform gives the same level).

#include "hazsim/core/danger.hpp"

namespace hazsim {

//! The level whose bracket of the cumulative PMF holds u ∈ [0, 1) (summed from level 1 in order):
//! a level drawn from `pmf` with a uniform u. Rounding that leaves u above the sum gives 5.
int level_at(const DangerPmf& pmf, double u);

} // namespace hazsim
