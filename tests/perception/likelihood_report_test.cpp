#include "hazsim/perception/likelihood_report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

LikelihoodMatrix with_diagonal(const std::array<double, 5>& diagonal) {
  std::array<std::array<double, 5>, 5> rows{};
  for (int i = 0; i < 5; ++i) {
    for (int d = 0; d < 5; ++d) {
      rows[i][d] = i == d ? diagonal[d] : (1 - diagonal[d]) / 4;
    }
  }
  return LikelihoodMatrix::from_rows(rows);
}

TEST(LikelihoodReport, FindsThePapersTwoObservations) {
  const LikelihoodShape paper_like = likelihood_shape(with_diagonal({0.6, 0.4, 0.35, 0.4, 0.7}));
  EXPECT_EQ(paper_like.rows_peaking_on_diagonal, 5);
  EXPECT_TRUE(paper_like.extremes_highest);
  // Row 3: l(3|3) = 0.1 < l(3|d) = 0.15 elsewhere; the middle beats level 1.
  const LikelihoodShape other = likelihood_shape(with_diagonal({0.3, 0.4, 0.1, 0.4, 0.7}));
  EXPECT_EQ(other.rows_peaking_on_diagonal, 4);
  EXPECT_FALSE(other.extremes_highest);
  EXPECT_THAT(likelihood_text(with_diagonal({0.6, 0.4, 0.35, 0.4, 0.7})),
              ::testing::HasSubstr("5 of 5; diagonal highest at d = 1 and 5: yes"));
}

} // namespace
} // namespace hazsim
