#pragma once
//! \file enum_text.hpp
//! An enumeration's words, declared once: each value with the one word that files, the command
//! line and reports spell it with. Both directions (name, parse), the list of words (for help texts
//! and "did you mean"), and the words in a sentence come from the one table, so that a value and
//! its word cannot drift apart.

#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hazsim {

template <class Enum> class EnumText {
public:
  EnumText(std::initializer_list<std::pair<Enum, std::string_view>> words) : words_(words) {}

  //! The word of `value` (std::logic_error for a value the table leaves out: a programming error).
  std::string_view name(Enum value) const {
    for (const auto& [candidate, word] : words_) {
      if (candidate == value) {
        return word;
      }
    }
    throw std::logic_error("EnumText: a value without a word");
  }
  //! The value a word names; nothing for any other text.
  std::optional<Enum> parse(std::string_view text) const {
    for (const auto& [value, word] : words_) {
      if (word == text) {
        return value;
      }
    }
    return std::nullopt;
  }
  //! Every word, in declaration order.
  std::vector<std::string_view> words() const {
    std::vector<std::string_view> list;
    for (const auto& entry : words_) {
      list.push_back(entry.second);
    }
    return list;
  }
  //! "a, b or c" — for messages.
  std::string words_text() const {
    std::string text;
    for (std::size_t i = 0; i < words_.size(); ++i) {
      text += (i == 0 ? "" : i + 1 == words_.size() ? " or " : ", ") + std::string(words_[i].second);
    }
    return text;
  }

private:
  std::vector<std::pair<Enum, std::string_view>> words_;
};

} // namespace hazsim
