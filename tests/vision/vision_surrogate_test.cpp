#include "hazsim/vision/vision_surrogate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

namespace hazsim {
namespace {

const DangerVotes kVotes{1, 2, 7, 4, 1};

SurrogateParameters parameters(double noise, double lapse, double temperature = 1.5) {
  SurrogateParameters p;
  p.noise_sd = noise;
  p.lapse_rate = lapse;
  p.temperature = temperature;
  return p;
}

TEST(VisionSurrogate, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  const SurrogateParameters p = parameters(0.8, 0.2);
  int differing_levels = 0, differing_confidences = 0;
  for (std::uint64_t image = 0; image < 200; ++image) {
    const SurrogateOutput a = surrogate_output(kVotes, p, 11, image);
    const SurrogateOutput again = surrogate_output(kVotes, p, 11, image);
    EXPECT_EQ(a.level, again.level);
    EXPECT_EQ(a.confidence, again.confidence); // bit-identical
    EXPECT_EQ(a.lapsed, again.lapsed);
    const SurrogateOutput other = surrogate_output(kVotes, p, 12, image);
    differing_levels += other.level != a.level ? 1 : 0;
    differing_confidences += other.confidence != a.confidence ? 1 : 0;
  }
  EXPECT_EQ(differing_confidences, 200); // continuous noise: every draw differs
  EXPECT_GT(differing_levels, 40);       // and so do many estimates
}

TEST(VisionSurrogate, ConfidenceIsAPmfWhoseArgmaxIsTheLevelWhateverTheTemperature) {
  for (std::uint64_t image = 0; image < 50; ++image) {
    const SurrogateOutput hot = surrogate_output(kVotes, parameters(0.8, 0.2, 5.0), 3, image);
    const SurrogateOutput cold = surrogate_output(kVotes, parameters(0.8, 0.2, 0.2), 3, image);
    EXPECT_EQ(hot.level, cold.level);
    EXPECT_NEAR(std::accumulate(hot.confidence.begin(), hot.confidence.end(), 0.0), 1.0, 1e-12);
    EXPECT_EQ(static_cast<int>(std::max_element(cold.confidence.begin(), cold.confidence.end()) -
                               cold.confidence.begin()) + 1,
              cold.level);
    // Colder means more confident.
    EXPECT_GT(*std::max_element(cold.confidence.begin(), cold.confidence.end()),
              *std::max_element(hot.confidence.begin(), hot.confidence.end()));
  }
}

TEST(VisionSurrogate, SmoothedVotesArePositiveAndSumToOne) {
  const DangerPmf pmf = smoothed_vote_pmf({0, 0, 15, 0, 0}, 0.5);
  EXPECT_NEAR(pmf[2], 15.5 / 17.5, 1e-15);
  EXPECT_NEAR(pmf[0], 0.5 / 17.5, 1e-15);
  EXPECT_NEAR(std::accumulate(pmf.begin(), pmf.end(), 0.0), 1.0, 1e-15);
}

TEST(VisionSurrogate, ExactDistributionMatchesTheSampledFrequencies) {
  const SurrogateParameters p = parameters(0.7, 0.3);
  const GaussHermiteRule rule = GaussHermiteRule::with_points(48);
  const DangerPmf exact = surrogate_level_distribution(kVotes, p, rule);
  EXPECT_NEAR(std::accumulate(exact.begin(), exact.end(), 0.0), 1.0, 1e-10);
  constexpr int kDraws = 40000;
  std::array<int, 5> counts{};
  int lapses = 0;
  for (std::uint64_t image = 0; image < kDraws; ++image) {
    const SurrogateOutput output = surrogate_output(kVotes, p, 5, image);
    ++counts[static_cast<std::size_t>(output.level - 1)];
    lapses += output.lapsed ? 1 : 0;
  }
  for (std::size_t d = 0; d < 5; ++d) {
    const double frequency = static_cast<double>(counts[d]) / kDraws;
    const double sd = std::sqrt(exact[d] * (1 - exact[d]) / kDraws);
    EXPECT_NEAR(frequency, exact[d], 4.5 * sd) << "level " << d + 1;
  }
  EXPECT_NEAR(static_cast<double>(lapses) / kDraws, 0.3, 4.5 * std::sqrt(0.3 * 0.7 / kDraws));
}

TEST(VisionSurrogate, LapsesCarryNoInformationAboutTheImage) {
  const GaussHermiteRule rule = GaussHermiteRule::with_points(48);
  const DangerPmf always = surrogate_level_distribution(kVotes, parameters(0.7, 1.0), rule);
  for (double p : always) {
    EXPECT_NEAR(p, 0.2, 1e-12);
  }
  // Small noise and no lapse: the estimate is the vote mode.
  const DangerPmf sharp = surrogate_level_distribution(kVotes, parameters(0.05, 0.0), rule);
  EXPECT_NEAR(sharp[2], 1.0, 1e-9);
}

TEST(VisionSurrogate, RefusesParametersOutOfRange) {
  EXPECT_THROW(surrogate_output(kVotes, parameters(0, 0.1), 1, 0), std::invalid_argument);
  EXPECT_THROW(surrogate_output(kVotes, parameters(1, 1.5), 1, 0), std::invalid_argument);
  EXPECT_THROW(surrogate_output(kVotes, parameters(1, 0.1, -1), 1, 0), std::invalid_argument);
  SurrogateParameters unsmoothed = parameters(1, 0.1);
  unsmoothed.smoothing = 0;
  EXPECT_THROW(surrogate_output(kVotes, unsmoothed, 1, 0), std::invalid_argument);
}

} // namespace
} // namespace hazsim
