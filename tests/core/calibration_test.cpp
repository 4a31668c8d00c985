#include "hazsim/core/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace hazsim {
namespace {

TEST(Calibration, BrierAndEceByHand) {
  // Forecasts 0.05, 0.15, 0.15, 0.95, 1.0 of outcomes 0, 1, 0, 1, 1.
  //   Brier = (0.0025 + 0.7225 + 0.0225 + 0.0025 + 0) / 5 = 0.15
  //   bins: [0, .1): 0.05 vs 0 → .05, n 1; [.1, .2): 0.15 vs 0.5 → .35, n 2; [.9, 1]: 0.975 vs 1 → .025, n 2
  //   ECE = (1 · .05 + 2 · .35 + 2 · .025) / 5 = 0.16
  CalibrationAccumulator accumulator;
  const double estimates[] = {0.05, 0.15, 0.15, 0.95, 1.0};
  const bool outcomes[] = {false, true, false, true, true};
  for (int i = 0; i < 5; ++i) {
    accumulator.add(estimates[i], outcomes[i]);
  }
  const CalibrationSummary summary = accumulator.summary();
  EXPECT_EQ(summary.count, 5u);
  EXPECT_NEAR(summary.brier, 0.15, 1e-15);
  EXPECT_NEAR(summary.ece, 0.16, 1e-15);
  EXPECT_NEAR(summary.mean_estimate, 0.46, 1e-15);
  EXPECT_NEAR(summary.mean_outcome, 0.6, 1e-15);
  ASSERT_EQ(summary.bins.size(), 10u);
  EXPECT_EQ(summary.bins[1].count, 2u);
  EXPECT_NEAR(summary.bins[1].mean_estimate, 0.15, 1e-15);
  EXPECT_NEAR(summary.bins[1].mean_outcome, 0.5, 1e-15);
  EXPECT_EQ(summary.bins[9].count, 2u); // ŝ = 1 is in the last bin
  EXPECT_NEAR(summary.bins[9].low, 0.9, 1e-15);
  EXPECT_EQ(summary.bins[9].high, 1.0);
  EXPECT_EQ(summary.bins[5].count, 0u);
  EXPECT_TRUE(std::isnan(summary.bins[5].mean_estimate));
}

TEST(Calibration, APerfectForecastAndMergingInOrder) {
  // Always 0.25 for an event that happens a quarter of the time: calibrated (ECE 0), Brier 3/16.
  CalibrationAccumulator whole(4), first(4), second(4);
  for (int i = 0; i < 8; ++i) {
    whole.add(0.25, i % 4 == 0);
    (i < 4 ? first : second).add(0.25, i % 4 == 0);
  }
  first.merge(second);
  EXPECT_EQ(whole.summary().ece, 0.0);
  EXPECT_NEAR(whole.summary().brier, 3.0 / 16, 1e-15);
  EXPECT_EQ(first.summary().brier, whole.summary().brier);
  EXPECT_EQ(first.summary().bins[1].count, 8u);
  EXPECT_THROW(first.merge(CalibrationAccumulator(5)), std::invalid_argument);
  EXPECT_THROW(whole.add(1.5, true), std::invalid_argument);
  EXPECT_THROW(whole.add(std::nan(""), true), std::invalid_argument);
  EXPECT_THROW(CalibrationAccumulator(0), std::invalid_argument);
  EXPECT_EQ(CalibrationAccumulator().summary().count, 0u);
}

} // namespace
} // namespace hazsim
