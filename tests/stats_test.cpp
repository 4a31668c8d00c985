// Wilson intervals and the exact McNemar test against hand-computed values.

#include "hazsim/core/stats.hpp"

#include <gtest/gtest.h>

#include <cmath>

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
