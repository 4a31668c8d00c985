#pragma once
//! \file danger.hpp
//! The 5-point danger scale (1 low … 5 extreme) and the ground-truth rule shared by every part.

#include <array>

namespace hazsim {

inline constexpr int kDangerLevels = 5;

//! A probability mass function over danger levels; index 0 is level 1.
using DangerPmf = std::array<double, kDangerLevels>;
//! Vote counts per danger level; index 0 is level 1.
using DangerVotes = std::array<int, kDangerLevels>;

//! The normalised votes: an image's true danger PMF.
DangerPmf pmf_from_votes(const DangerVotes& votes);

//! True when more than one level has the top vote count.
bool has_tied_mode(const DangerVotes& votes);

//! The ground-truth danger D̃ of the dataset: the most voted level; when several levels tie,
//! the floor of the mean of the tied levels (this is what the dataset's stored `mode` holds).
int ground_truth_level(const DangerVotes& votes);

//! True for 1..5.
constexpr bool is_danger_level(long long level) { return level >= 1 && level <= kDangerLevels; }

} // namespace hazsim
