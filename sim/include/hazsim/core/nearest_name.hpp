#pragma once
//! \file nearest_name.hpp
//! "Did you mean …?" for a mistyped name: the optimal string alignment distance (Damerau–
//! Levenshtein restricted to one edit per substring: insertions, deletions, substitutions and
//! swaps of two adjacent characters, each counting 1) and the known name nearest to a typed one,
//! offered only when so few edits separate them that a typo is the likely story.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace hazsim {

//! The optimal string alignment distance between `a` and `b`, counted in bytes (a non-ASCII
//! character is several bytes; names are ASCII).
std::size_t edit_distance(std::string_view a, std::string_view b);

//! The candidate nearest to `typed`, when it is a likely typo of it: at least one edit and at most
//! max(1, n / 4) edits away, n the shorter length, and fewer edits than n (no name is suggested for
//! a one-letter word). Among equally near candidates, the first.
std::optional<std::string> nearest_name(std::string_view typed, std::span<const std::string> candidates);

//! "; did you mean 'NAME'?" with the nearest candidate, or "" when none is near enough: the end of
//! an "unknown …" message.
std::string did_you_mean(std::string_view typed, std::span<const std::string> candidates);

} // namespace hazsim
