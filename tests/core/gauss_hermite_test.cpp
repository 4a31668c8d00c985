#include "hazsim/core/gauss_hermite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

namespace hazsim {
namespace {

double expectation(const GaussHermiteRule& rule, double (*f)(double, double), double a) {
  double sum = 0;
  for (std::size_t i = 0; i < rule.nodes.size(); ++i) {
    sum += rule.weights[i] * f(rule.nodes[i], a);
  }
  return sum;
}

double phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

TEST(GaussHermite, IntegratesNormalMomentsExactly) {
  const GaussHermiteRule rule = GaussHermiteRule::with_points(10);
  EXPECT_NEAR(std::accumulate(rule.weights.begin(), rule.weights.end(), 0.0), 1.0, 1e-13);
  EXPECT_NEAR(expectation(rule, [](double x, double) { return x; }, 0), 0.0, 1e-13);
  EXPECT_NEAR(expectation(rule, [](double x, double) { return x * x; }, 0), 1.0, 1e-12);
  EXPECT_NEAR(expectation(rule, [](double x, double) { return std::pow(x, 4); }, 0), 3.0, 1e-11);
  EXPECT_NEAR(expectation(rule, [](double x, double) { return std::pow(x, 8); }, 0), 105.0, 1e-9);
  EXPECT_TRUE(std::is_sorted(rule.nodes.begin(), rule.nodes.end()));
}

TEST(GaussHermite, MatchesAClosedFormProbability) {
  // E[Φ(a + X)] = P(Y < a + X) = Φ(a / √2) for independent standard normals X, Y.
  const GaussHermiteRule rule = GaussHermiteRule::with_points(48);
  for (double a : {-3.0, -1.0, 0.0, 0.5, 2.0, 6.0}) {
    EXPECT_NEAR(expectation(rule, [](double x, double shift) { return phi(shift + x); }, a), phi(a / std::numbers::sqrt2),
                1e-9)
        << "a = " << a;
  }
}

TEST(GaussHermite, RefusesNoPoints) { EXPECT_THROW(GaussHermiteRule::with_points(0), std::invalid_argument); }

} // namespace
} // namespace hazsim
