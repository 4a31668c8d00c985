// Wilson intervals and the exact McNemar test against hand-computed values.

#include "hazsim/core/stats.hpp"

#include "hazsim/core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hazsim {
namespace {

TEST(Wilson, KnownValues) {
  const Interval half = wilson_interval(5, 10);
  EXPECT_NEAR(half.low, 0.236593, 1e-6);
  EXPECT_NEAR(half.high, 0.763407, 1e-6);
  const Interval none = wilson_interval(0, 10);
  EXPECT_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 0.277533, 1e-6);
  const Interval all = wilson_interval(10, 10);
  EXPECT_EQ(all.high, 1.0);
  EXPECT_NEAR(all.low, 0.722467, 1e-6);
  const Interval empty = wilson_interval(0, 0);
  EXPECT_EQ(empty.low, 0.0);
  EXPECT_EQ(empty.high, 1.0);
}

TEST(McNemar, ExactBinomialTails) {
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 2.0 / 32.0, 1e-15);
  EXPECT_NEAR(mcnemar_exact_p(7, 3), 2.0 * (1 + 10 + 45 + 120) / 1024.0, 1e-15);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(5, 5), 1.0);
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(3, 4), 1.0); // 2 · P(X ≤ 3 | 7) > 1 is capped
}

TEST(McNemar, LargeCountsMatchALogSpaceSum) {
  const std::uint64_t b = 400;
  const std::uint64_t c = 600;
  const double n = static_cast<double>(b + c);
  double tail = 0;
  for (std::uint64_t i = 0; i <= b; ++i) {
    const double k = static_cast<double>(i);
    tail += std::exp(std::lgamma(n + 1) - std::lgamma(k + 1) - std::lgamma(n - k + 1) - n * std::log(2.0));
  }
  EXPECT_NEAR(mcnemar_exact_p(b, c) / (2 * tail), 1.0, 1e-9);
  EXPECT_LT(mcnemar_exact_p(b, c), 1e-9);
}

TEST(Paired, DifferenceAndItsInterval) {
  const PairedCounts counts{50, 30, 10, 10}; // A: 80 %, B: 60 %
  const PairedComparison comparison = compare_paired(counts);
  EXPECT_NEAR(comparison.difference, 0.2, 1e-15);
  EXPECT_LT(comparison.difference_interval.low, 0.2);
  EXPECT_GT(comparison.difference_interval.high, 0.2);
  EXPECT_NEAR(comparison.mcnemar_p, mcnemar_exact_p(30, 10), 0);
  const double variance = (40 - 400.0 / 100) / (100.0 * 100.0);
  EXPECT_NEAR(comparison.difference_interval.high - 0.2, kZ95 * std::sqrt(variance), 1e-12);
}

} // namespace
} // namespace hazsim

namespace hazsim {
namespace {

TEST(MeanWithInterval, IsTheMeanPlusMinusZTimesTheStandardError) {
  const std::vector<double> values{1, 2, 3, 4};
  const MeanEstimate estimate = mean_with_interval(values);
  // By hand: mean 2.5, sample variance 5/3, standard error sqrt(5/3 / 4) = 0.6455.
  EXPECT_DOUBLE_EQ(estimate.mean, 2.5);
  EXPECT_NEAR(estimate.interval.high - 2.5, kZ95 * std::sqrt(5.0 / 12.0), 1e-12);
  EXPECT_NEAR(2.5 - estimate.interval.low, kZ95 * std::sqrt(5.0 / 12.0), 1e-12);
  EXPECT_EQ(mean_with_interval(std::vector<double>{7}).interval.low, 7.0);
}

TEST(RatioOfMeans, GivesTheRatioAndAnIntervalHoldingTheTrueOneNineteenTimesInTwenty) {
  // b = 2a exactly: the ratio is ½ with no spread at all.
  const std::vector<double> a{0.1, 0.3, 0.2, 0.4}, b{0.2, 0.6, 0.4, 0.8};
  const auto exact = ratio_of_means(a, b);
  ASSERT_TRUE(exact);
  EXPECT_DOUBLE_EQ(exact->mean, 0.5);
  EXPECT_NEAR(exact->interval.low, 0.5, 1e-12);
  EXPECT_NEAR(exact->interval.high, 0.5, 1e-12);
  // Paired 0/1 differences as a leaderboard has them (a = planner − reference, b = oracle −
  // reference, correlated through the shared reference): over 400 samples of 500 runs the
  // interval holds the true ratio about 95 % of the time. True means: E a = 0.3 − 0.2 = 0.1,
  // E b = 0.5 − 0.2 = 0.3, ratio 1/3.
  RandomStream random(5, RandomPurpose::test);
  int covered = 0;
  for (int sample = 0; sample < 400; ++sample) {
    std::vector<double> xs, ys;
    for (int run = 0; run < 500; ++run) {
      const double u = random.uniform();
      const double reference = u < 0.2 ? 1 : 0, planner = u < 0.3 ? 1 : 0, oracle = u < 0.5 ? 1 : 0;
      xs.push_back(planner - reference);
      ys.push_back(oracle - reference);
    }
    const auto ratio = ratio_of_means(xs, ys);
    ASSERT_TRUE(ratio);
    covered += ratio->interval.low <= 1.0 / 3 && 1.0 / 3 <= ratio->interval.high ? 1 : 0;
  }
  EXPECT_GE(covered, 368); // 92 %
  EXPECT_LE(covered, 392); // 98 %
  EXPECT_FALSE(ratio_of_means(std::vector<double>{1, 2}, std::vector<double>{1, -1})); // b̄ = 0
  EXPECT_FALSE(ratio_of_means(std::vector<double>{1}, std::vector<double>{1}));
}

} // namespace
} // namespace hazsim
