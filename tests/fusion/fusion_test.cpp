#include "hazsim/fusion/fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

LikelihoodMatrix diagonal_heavy(double on_diagonal) {
  std::array<std::array<double, 5>, 5> rows{};
  for (int i = 0; i < 5; ++i) {
    for (int d = 0; d < 5; ++d) {
      rows[i][d] = i == d ? on_diagonal : (1 - on_diagonal) / 4;
    }
  }
  return LikelihoodMatrix::from_rows(rows);
}

TEST(Fusion, NoObservationGivesThePrior) {
  FusionSettings settings;
  settings.prior = {0.1, 0.2, 0.3, 0.2, 0.2};
  const DangerPmf pmf = DangerPosterior(settings).pmf();
  for (int d = 0; d < 5; ++d) {
    EXPECT_NEAR(pmf[d], settings.prior[d], 1e-15);
  }
}

TEST(Fusion, HandComputedPosterior) {
  // l(y = 2 | d) = 0.6 at d = 2 and 0.1 elsewhere; two observations of y = 2, uniform prior:
  // weights 0.01, 0.36, 0.01, 0.01, 0.01 → posterior 0.36 / 0.40 = 0.9 at d = 2, 0.025 elsewhere.
  const LikelihoodMatrix likelihood = diagonal_heavy(0.6);
  DangerPosterior posterior;
  posterior.observe(likelihood, 2);
  posterior.observe(likelihood, 2);
  const DangerPmf pmf = posterior.pmf();
  EXPECT_NEAR(pmf[1], 0.9, 1e-12);
  EXPECT_NEAR(pmf[0], 0.025, 1e-12);
  EXPECT_EQ(posterior.map_estimate(), 2);
  EXPECT_EQ(posterior.observations(), 2);
}

TEST(Fusion, VisionAndLanguageCombine) {
  // Vision says 4 (l_V = diagonal 0.5), one word says 5 (l_L = diagonal 0.4):
  // d=4: 0.5·0.15, d=5: 0.125·0.4, others 0.125·0.15.
  DangerPosterior posterior;
  posterior.observe(diagonal_heavy(0.5), 4);
  posterior.observe(diagonal_heavy(0.4), 5);
  const double w_other = 0.125 * 0.15, w4 = 0.5 * 0.15, w5 = 0.125 * 0.4;
  const double total = 3 * w_other + w4 + w5;
  const DangerPmf pmf = posterior.pmf();
  EXPECT_NEAR(pmf[3], w4 / total, 1e-12);
  EXPECT_NEAR(pmf[4], w5 / total, 1e-12);
  EXPECT_NEAR(pmf[0], w_other / total, 1e-12);
}

TEST(Fusion, LogSpaceEqualsTheDirectProductAndSurvivesUnderflow) {
  const LikelihoodMatrix likelihood = diagonal_heavy(0.3);
  DangerPosterior posterior;
  std::array<double, 5> direct{0.2, 0.2, 0.2, 0.2, 0.2};
  for (int k = 0; k < 20; ++k) {
    const int estimate = 1 + k % 5;
    posterior.observe(likelihood, estimate);
    for (int d = 1; d <= 5; ++d) {
      direct[d - 1] *= likelihood(estimate, d);
    }
  }
  const double total = direct[0] + direct[1] + direct[2] + direct[3] + direct[4];
  const DangerPmf pmf = posterior.pmf();
  for (int d = 0; d < 5; ++d) {
    EXPECT_NEAR(pmf[d], direct[d] / total, 1e-12);
  }
  // 2000 observations underflow a direct product (0.3^1000 < 1e-300); the log form does not.
  DangerPosterior long_run;
  for (int k = 0; k < 2000; ++k) {
    long_run.observe(likelihood, k % 2 ? 5 : 4);
  }
  const DangerPmf long_pmf = long_run.pmf();
  EXPECT_TRUE(std::isfinite(long_pmf[3]));
  EXPECT_NEAR(long_pmf[3], 0.5, 1e-9);
  EXPECT_NEAR(long_pmf[4], 0.5, 1e-9);
}

TEST(Fusion, ZeroEntriesAreFloored) {
  std::array<std::array<double, 5>, 5> rows{};
  rows[0] = {1, 0, 0, 0, 0}; // estimate 1 only ever seen at truth 1
  for (int i = 1; i < 5; ++i) rows[i] = {0, 0.25, 0.25, 0.25, 0.25};
  const LikelihoodMatrix likelihood = LikelihoodMatrix::from_rows(rows);
  FusionSettings settings;
  settings.likelihood_floor = 1e-3;
  DangerPosterior posterior(settings);
  posterior.observe(likelihood, 1);
  const DangerPmf pmf = posterior.pmf();
  EXPECT_GT(pmf[1], 0.0); // not ruled out for good
  EXPECT_NEAR(pmf[1], 1e-3 / (1 + 4e-3), 1e-12);
}

TEST(Fusion, SurvivalProbabilitySumsUpToTau) {
  const DangerPmf pmf{0.1, 0.2, 0.3, 0.25, 0.15};
  EXPECT_NEAR(survival_probability(pmf, 1), 0.1, 1e-15);
  EXPECT_NEAR(survival_probability(pmf, 3), 0.6, 1e-15);
  EXPECT_NEAR(survival_probability(pmf, 5), 1.0, 1e-15);
  // Rounding can make a PMF's entries sum to a little above 1; a probability stays at most 1.
  const DangerPmf rounded{std::nextafter(0.5, 1.0), std::nextafter(0.5, 1.0), 0, 0, 0};
  EXPECT_GT(rounded[0] + rounded[1], 1.0);
  EXPECT_EQ(survival_probability(rounded, 5), 1.0);
  EXPECT_EQ(most_probable_level(pmf), 3);
}

TEST(Fusion, RefusesBadSettings) {
  FusionSettings settings;
  settings.prior = {0.5, 0.5, 0, 0, 0};
  EXPECT_THROW(DangerPosterior{settings}, std::invalid_argument);
  settings = FusionSettings{};
  settings.likelihood_floor = 0;
  EXPECT_THROW(DangerPosterior{settings}, std::invalid_argument);
  DangerPosterior posterior;
  EXPECT_THROW(posterior.observe(LikelihoodMatrix::uniform(), 0), std::invalid_argument);
}

TEST(Fusion, PrecomputedFloorLogsGiveTheSamePosteriorBitForBit) {
  // The observation model takes the floored logs once (FloorLogLikelihood) and adds rows; that must
  // be exactly what observe() computes from the matrix, tempered or not, zeros floored.
  std::array<std::array<double, 5>, 5> rows{};
  rows[0] = {1, 0, 0, 0, 0};
  for (int i = 1; i < 5; ++i) rows[i] = {0, 0.25, 0.25, 0.25, 0.25};
  const LikelihoodMatrix floored = LikelihoodMatrix::from_rows(rows);
  const LikelihoodMatrix heavy = diagonal_heavy(0.43);
  FusionSettings settings;
  settings.prior = {0.1, 0.3, 0.2, 0.25, 0.15};
  const FloorLogLikelihood floored_logs(floored, settings.likelihood_floor);
  const FloorLogLikelihood heavy_logs(heavy, settings.likelihood_floor);
  DangerPosterior direct(settings), precomputed(settings);
  for (int step = 0; step < 40; ++step) {
    const int estimate = 1 + (step * 3 + 1) % 5;
    const double exponent = step % 3 == 0 ? 1.0 : 0.234;
    direct.observe(step % 2 ? heavy : floored, estimate, exponent);
    precomputed.observe_logs((step % 2 ? heavy_logs : floored_logs).row(estimate), exponent);
  }
  EXPECT_EQ(direct.pmf(), precomputed.pmf());
  EXPECT_EQ(direct.map_estimate(), precomputed.map_estimate());
  EXPECT_THROW(precomputed.observe_logs(heavy_logs.row(1), -1.0), std::invalid_argument);
}

TEST(TemperedFusion, ExponentOneIsThePlainPosteriorBitForBit) {
  // Irregular likelihoods and a non-uniform prior, many words: the default and an explicit
  // exponent of 1 must give identical log weights, so identical PMFs and MAPs.
  std::array<std::array<double, 5>, 5> rows{};
  for (int i = 0; i < 5; ++i) {
    for (int d = 0; d < 5; ++d) rows[i][d] = 0.05 + std::fmod(0.37 * (i + 1) * (d + 2), 1.0);
  }
  // Columns must sum to 1: normalise each column.
  for (int d = 0; d < 5; ++d) {
    double column = 0;
    for (int i = 0; i < 5; ++i) column += rows[i][d];
    for (int i = 0; i < 5; ++i) rows[i][d] /= column;
  }
  rows[3][1] = 0; // an entry below the floor
  const LikelihoodMatrix vision = LikelihoodMatrix::from_rows(rows);
  const LikelihoodMatrix language = diagonal_heavy(0.37);
  FusionSettings settings;
  settings.prior = {0.11, 0.23, 0.31, 0.2, 0.15};
  DangerPosterior plain(settings), tempered(settings);
  plain.observe(vision, 4);
  tempered.observe(vision, 4, 1.0);
  for (int w = 0; w < 25; ++w) {
    const int word = 1 + (w * 7 + 3) % 5;
    plain.observe(language, word);
    tempered.observe(language, word, 1.0);
  }
  EXPECT_EQ(plain.pmf(), tempered.pmf());
  EXPECT_EQ(plain.map_estimate(), tempered.map_estimate());
}

TEST(TemperedFusion, AnExponentScalesTheLogLikelihoodAfterTheFloor) {
  const LikelihoodMatrix likelihood = diagonal_heavy(0.6);
  // Twice with exponent ½ is once with exponent 1.
  DangerPosterior halves, once;
  halves.observe(likelihood, 2, 0.5);
  halves.observe(likelihood, 2, 0.5);
  once.observe(likelihood, 2);
  for (int d = 0; d < 5; ++d) {
    EXPECT_NEAR(halves.pmf()[d], once.pmf()[d], 1e-14);
  }
  // l(2|d)^½: 0.6^½ at d = 2, 0.1^½ elsewhere.
  DangerPosterior half;
  half.observe(likelihood, 2, 0.5);
  const double top = std::sqrt(0.6), other = std::sqrt(0.1);
  EXPECT_NEAR(half.pmf()[1], top / (top + 4 * other), 1e-14);
  // The floor first: l = 0 becomes floor^α, not 0^α.
  std::array<std::array<double, 5>, 5> rows{};
  rows[0] = {1, 0, 0, 0, 0};
  for (int i = 1; i < 5; ++i) rows[i] = {0, 0.25, 0.25, 0.25, 0.25};
  DangerPosterior floored;
  floored.observe(LikelihoodMatrix::from_rows(rows), 1, 0.5);
  const double f = std::sqrt(1e-3);
  EXPECT_NEAR(floored.pmf()[1], f / (1 + 4 * f), 1e-14);
  // Exponent 0 ignores the estimate.
  DangerPosterior ignored;
  ignored.observe(likelihood, 5, 0.0);
  EXPECT_EQ(ignored.pmf(), DangerPosterior().pmf());
  EXPECT_THROW(ignored.observe(likelihood, 5, -0.1), std::invalid_argument);
  EXPECT_THROW(ignored.observe(likelihood, 5, std::nan("")), std::invalid_argument);
  EXPECT_THROW(ignored.observe(likelihood, 5, INFINITY), std::invalid_argument);
}

} // namespace
} // namespace hazsim
