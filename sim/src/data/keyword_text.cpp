#include "hazsim/data/keyword_text.hpp"

#include <algorithm>

namespace hazsim {
namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
char to_lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
} // namespace

std::string normalize_keyword(std::string_view text) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && is_space(text[begin])) {
    ++begin;
  }
  while (end > begin && is_space(text[end - 1])) {
    --end;
  }
  std::string normalized(text.substr(begin, end - begin));
  std::transform(normalized.begin(), normalized.end(), normalized.begin(), to_lower);
  return normalized;
}

bool is_single_word(std::string_view normalized) {
  return !normalized.empty() && std::none_of(normalized.begin(), normalized.end(), is_space);
}

std::vector<std::string> split_words(std::string_view normalized) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < normalized.size()) {
    while (i < normalized.size() && is_space(normalized[i])) {
      ++i;
    }
    std::size_t j = i;
    while (j < normalized.size() && !is_space(normalized[j])) {
      ++j;
    }
    if (j > i) {
      words.emplace_back(normalized.substr(i, j - i));
    }
    i = j;
  }
  return words;
}

} // namespace hazsim
