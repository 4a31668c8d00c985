#pragma once
//! \file keyword_text.hpp
//! How keyword text typed by annotators is compared: trimmed and lower-cased (ASCII; the dataset
//! holds no other characters). A "single word" has no whitespace left inside.

#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! Trimmed, lower-cased text.
std::string normalize_keyword(std::string_view text);

//! True when the normalised text is one non-empty word.
bool is_single_word(std::string_view normalized);

//! The whitespace-separated words of a normalised text.
std::vector<std::string> split_words(std::string_view normalized);

} // namespace hazsim
