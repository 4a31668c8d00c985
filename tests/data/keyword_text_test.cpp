#include "hazsim/data/keyword_text.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

TEST(KeywordText, NormalisesCaseAndSurroundingSpace) {
  EXPECT_EQ(normalize_keyword("  Fire\t"), "fire");
  EXPECT_EQ(normalize_keyword("Building Collapse "), "building collapse");
  EXPECT_EQ(normalize_keyword(""), "");
}

TEST(KeywordText, SingleWords) {
  EXPECT_TRUE(is_single_word("fire"));
  EXPECT_TRUE(is_single_word("x-ray"));
  EXPECT_FALSE(is_single_word("building collapse"));
  EXPECT_FALSE(is_single_word(""));
  EXPECT_EQ(split_words("building  collapse"), (std::vector<std::string>{"building", "collapse"}));
}

} // namespace
} // namespace hazsim
