#include "hazsim/perception/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hazsim {
namespace {

TEST(DangerMetrics, HandComputedExample) {
  // errors: 0, +1, −2, 0, +4 → exact 2/5, |e| ≤ 1: 3/5, squared sum 0+1+4+0+16 = 21
  const std::vector<int> predicted{3, 2, 1, 5, 5};
  const std::vector<int> truth{3, 1, 3, 5, 1};
  const DangerMetrics m = danger_metrics(predicted, truth);
  EXPECT_EQ(m.count, 5u);
  EXPECT_DOUBLE_EQ(m.top1, 0.4);
  EXPECT_DOUBLE_EQ(m.off_by_one, 0.6);
  EXPECT_DOUBLE_EQ(m.rmse, std::sqrt(21.0 / 5));
}

TEST(DangerMetrics, PerfectAndEmpty) {
  const std::vector<int> levels{1, 2, 3, 4, 5};
  const DangerMetrics perfect = danger_metrics(levels, levels);
  EXPECT_DOUBLE_EQ(perfect.top1, 1.0);
  EXPECT_DOUBLE_EQ(perfect.rmse, 0.0);
  EXPECT_DOUBLE_EQ(perfect.off_by_one, 1.0);
  EXPECT_EQ(danger_metrics({}, {}).count, 0u);
  EXPECT_THROW(danger_metrics(levels, std::vector<int>{1}), std::invalid_argument);
}

} // namespace
} // namespace hazsim
