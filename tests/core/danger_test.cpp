#include "hazsim/core/danger.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

TEST(Danger, PmfIsTheNormalisedVotes) {
  const DangerPmf pmf = pmf_from_votes({1, 5, 4, 5, 0});
  EXPECT_DOUBLE_EQ(pmf[0], 1.0 / 15);
  EXPECT_DOUBLE_EQ(pmf[1], 5.0 / 15);
  EXPECT_DOUBLE_EQ(pmf[4], 0.0);
}

TEST(Danger, GroundTruthIsTheArgmaxWithoutTies) {
  EXPECT_EQ(ground_truth_level({0, 0, 0, 0, 15}), 5);
  EXPECT_EQ(ground_truth_level({2, 7, 3, 2, 1}), 2);
  EXPECT_FALSE(has_tied_mode({2, 7, 3, 2, 1}));
}

TEST(Danger, TiesTakeTheFloorOfTheMeanOfTheTiedLevels) {
  EXPECT_TRUE(has_tied_mode({1, 5, 4, 5, 0}));
  EXPECT_EQ(ground_truth_level({1, 5, 4, 5, 0}), 3);  // levels 2 and 4 → 3
  EXPECT_EQ(ground_truth_level({5, 5, 0, 0, 5}), 2);  // (1 + 2 + 5) / 3 = 2.67 → 2
  EXPECT_EQ(ground_truth_level({0, 0, 0, 7, 7}), 4);  // 4.5 → 4
  EXPECT_EQ(ground_truth_level({3, 3, 3, 3, 3}), 3);
}

} // namespace
} // namespace hazsim
