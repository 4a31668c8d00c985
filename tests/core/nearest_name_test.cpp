// The edit distance behind "did you mean …?" and when a suggestion is made.

#include "hazsim/core/nearest_name.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hazsim {
namespace {

TEST(EditDistance, CountsInsertionsDeletionsSubstitutionsAndAdjacentSwaps) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("seed", "seed"), 0u);
  EXPECT_EQ(edit_distance("", "runs"), 4u);
  EXPECT_EQ(edit_distance("runs", ""), 4u);
  EXPECT_EQ(edit_distance("seed", "seeed"), 1u);       // insertion
  EXPECT_EQ(edit_distance("speed", "sped"), 1u);       // deletion
  EXPECT_EQ(edit_distance("taus", "tavs"), 1u);        // substitution
  EXPECT_EQ(edit_distance("sensing_range", "sensing_rnage"), 1u); // one swap, not two substitutions
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  // Optimal string alignment, not unrestricted Damerau–Levenshtein: a swapped pair is not edited again.
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);
}

TEST(EditDistance, IsSymmetric) {
  const std::vector<std::string> words{"risk-aware", "riskaware", "shortest-path", "hindsight", "pomcp", "", "a"};
  for (const std::string& a : words) {
    for (const std::string& b : words) {
      EXPECT_EQ(edit_distance(a, b), edit_distance(b, a)) << a << " / " << b;
    }
  }
}

TEST(NearestName, SuggestsALikelyTypo) {
  const std::vector<std::string> keys{"name", "seed", "runs", "taus", "sensing_range", "step_cap"};
  EXPECT_EQ(nearest_name("sensing_rnage", keys), "sensing_range");
  EXPECT_EQ(nearest_name("seeed", keys), "seed");
  EXPECT_EQ(nearest_name("step-cap", keys), "step_cap");
  EXPECT_EQ(did_you_mean("sensing_rnage", keys), "; did you mean 'sensing_range'?");
}

TEST(NearestName, StaysQuietForWordsThatAreNotTypos) {
  const std::vector<std::string> keys{"name", "seed", "runs", "taus", "world", "images"};
  EXPECT_EQ(nearest_name("colour", keys), std::nullopt);   // two edits from "world", six letters
  EXPECT_EQ(nearest_name("prior", keys), std::nullopt);    // a real word of its own
  EXPECT_EQ(nearest_name("seed", keys), std::nullopt);     // the name itself is no typo
  EXPECT_EQ(nearest_name("s", std::vector<std::string>{"t"}), std::nullopt); // one letter: anything is one edit away
  EXPECT_EQ(nearest_name("seed", std::vector<std::string>{}), std::nullopt);
  EXPECT_EQ(did_you_mean("colour", keys), "");
}

TEST(NearestName, AllowsMoreEditsInLongerNames) {
  const std::vector<std::string> keys{"likelihood_floor", "hazard_probability"};
  EXPECT_EQ(nearest_name("likelyhood_flor", keys), "likelihood_floor"); // two edits in 15 letters
  EXPECT_EQ(nearest_name("hazrd_probabilty", keys), "hazard_probability");
  EXPECT_EQ(nearest_name("lklhd_flr", keys), std::nullopt);
}

TEST(NearestName, PrefersTheNearestAndThenTheFirst) {
  EXPECT_EQ(nearest_name("samplse", std::vector<std::string>{"simples", "samples"}), "samples"); // a swap beats two edits
  // "VL-1O" is one edit from both: the first listed wins.
  EXPECT_EQ(nearest_name("VL-1O", std::vector<std::string>{"VL-10", "VL-1"}), "VL-10");
  EXPECT_EQ(nearest_name("VL-1O", std::vector<std::string>{"VL-1", "VL-10"}), "VL-1");
}

} // namespace
} // namespace hazsim
