// The anytime-valid intervals (core/confidence_sequence.hpp): each checked against a direct
// evaluation of its definition, then by simulation — monitored after every block, over 1000
// Bernoulli problems with known p, they miss the truth at any time in at most 5 % of problems,
// where a Wilson interval monitored the same way misses far more often.

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/rng.hpp"

#include <boost/math/special_functions/beta.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

// M_n(m) for the Beta(½, ½) mixture, straight from its definition.
double rate_martingale(double s, double f, double m) {
  return boost::math::beta(0.5 + s, 0.5 + f) / boost::math::beta(0.5, 0.5) / (std::pow(m, s) * std::pow(1 - m, f));
}

TEST(ConfidenceSequenceTest, ARateIntervalIsWhereTheMixtureMartingaleIsBelowOneOverAlpha) {
  for (const auto& [s, n] : {std::pair<std::uint64_t, std::uint64_t>{3, 10}, {0, 40}, {40, 40}, {17, 100}, {512, 1000}}) {
    const Interval ci = rate_confidence_sequence(s, n);
    const double sf = static_cast<double>(s), ff = static_cast<double>(n - s);
    if (s > 0) {
      EXPECT_NEAR(rate_martingale(sf, ff, ci.low), 1 / kSequenceAlpha, 1e-6 / kSequenceAlpha) << s << "/" << n;
    } else {
      EXPECT_EQ(ci.low, 0.0);
    }
    if (s < n) {
      EXPECT_NEAR(rate_martingale(sf, ff, ci.high), 1 / kSequenceAlpha, 1e-6 / kSequenceAlpha) << s << "/" << n;
    } else {
      EXPECT_EQ(ci.high, 1.0);
    }
    // Inside, the martingale is below the level; the observed rate is always inside.
    const double rate = sf / static_cast<double>(n);
    EXPECT_LT(rate_martingale(sf, ff, rate), 1 / kSequenceAlpha);
    EXPECT_LE(ci.low, rate);
    EXPECT_GE(ci.high, rate);
  }
  EXPECT_EQ(rate_confidence_sequence(0, 0).low, 0.0);
  EXPECT_EQ(rate_confidence_sequence(0, 0).high, 1.0);
}

TEST(ConfidenceSequenceTest, IsWiderThanTheFixedSampleIntervalAndShrinksWithTheRuns) {
  double last = 1;
  for (std::uint64_t n = 100; n <= 100'000; n *= 10) {
    const Interval sequence = rate_confidence_sequence(n / 2, n), fixed = wilson_interval(n / 2, n);
    EXPECT_GT(sequence.high - sequence.low, fixed.high - fixed.low) << n; // the price of looking any time
    EXPECT_LT(sequence.high - sequence.low, last);
    last = sequence.high - sequence.low;
  }
}

TEST(ConfidenceSequenceTest, AfterTheRunsForATargetEverySuccessCountMeetsIt) {
  for (const double target : {0.1, 0.05}) {
    const std::uint64_t n = sequence_runs_for(target);
    double widest = 0, widest_before = 0;
    for (std::uint64_t k = 0; k <= n; ++k) { // every count, by brute force
      widest = std::max(widest, sequence_half_width(k, n));
    }
    for (std::uint64_t k = 0; k <= n - 2; ++k) {
      widest_before = std::max(widest_before, sequence_half_width(k, n - 2));
    }
    EXPECT_LE(widest, target) << n;
    EXPECT_GT(widest_before, target) << n; // and not fewer
    EXPECT_GT(n, fixed_runs_for(target));   // the fixed design needs fewer runs
  }
}

// The profile likelihood of a difference by brute force: the best q on a fine grid of s.
double brute_profile(double a, double b, double tie, double delta) {
  double best = -INFINITY;
  for (int i = 0; i <= 200'000; ++i) {
    const double s = std::abs(delta) + (1 - std::abs(delta)) * i / 200'000.0;
    const auto term = [](double n, double q) { return n == 0 ? 0.0 : n * std::log(q); };
    best = std::max(best, term(a, (s + delta) / 2) + term(b, (s - delta) / 2) + term(tie, 1 - s));
  }
  return best;
}

TEST(ConfidenceSequenceTest, ADifferenceIntervalIsTheProjectionOfTheTrinomialSequence) {
  for (const PairedCounts counts : {PairedCounts{30, 12, 4, 54}, PairedCounts{0, 5, 0, 0}, PairedCounts{10, 0, 0, 10},
                                    PairedCounts{400, 61, 33, 506}}) {
    const Interval ci = difference_confidence_sequence(counts);
    const double a = static_cast<double>(counts.only_cell), b = static_cast<double>(counts.only_baseline);
    const double tie = static_cast<double>(counts.both + counts.neither), n = a + b + tie;
    // log of the Dirichlet(½, ½, ½) mixture's probability of the counts, from its definition.
    const double log_mixture = std::lgamma(1.5) - std::lgamma(1.5 + n) + std::lgamma(0.5 + a) + std::lgamma(0.5 + b) +
                               std::lgamma(0.5 + tie) - 3 * std::lgamma(0.5);
    const double estimate = (a - b) / n;
    EXPECT_LE(ci.low, estimate);
    EXPECT_GE(ci.high, estimate);
    for (const double end : {ci.low, ci.high}) {
      if (std::abs(end) < 1) { // an interior end: log M = log 1/α there
        EXPECT_NEAR(log_mixture - brute_profile(a, b, tie, end), std::log(1 / kSequenceAlpha), 1e-3);
      }
    }
    EXPECT_EQ(difference_excludes_zero(counts), ci.low > 0 || ci.high < 0);
  }
}

// The share of `problems` Bernoulli problems, p evenly spread over [0.01, 0.99], whose interval
// misses p at some look, checked after every block of `block` runs up to `looks` blocks.
template <typename IntervalOf> double miss_rate(IntervalOf interval_of, int problems, int block, int looks) {
  int missed = 0;
  for (int problem = 0; problem < problems; ++problem) {
    const double p = 0.01 + 0.98 * problem / (problems - 1);
    RandomStream stream(2028, RandomPurpose::test, static_cast<std::uint64_t>(problem));
    std::uint64_t successes = 0, n = 0;
    for (int look = 0; look < looks; ++look) {
      for (int r = 0; r < block; ++r, ++n) {
        successes += stream.uniform() < p ? 1 : 0;
      }
      const Interval ci = interval_of(successes, n);
      if (p < ci.low || p > ci.high) {
        ++missed;
        break;
      }
    }
  }
  return static_cast<double>(missed) / problems;
}

TEST(ConfidenceSequenceTest, MonitoredAfterEveryBlockItMissesInAtMostFivePercentOfProblems) {
  const double sequence = miss_rate([](std::uint64_t s, std::uint64_t n) { return rate_confidence_sequence(s, n); },
                                    1000, 20, 100);
  const double fixed = miss_rate([](std::uint64_t s, std::uint64_t n) { return wilson_interval(s, n); }, 1000, 20, 100);
  RecordProperty("sequence_miss_rate", std::to_string(sequence));
  RecordProperty("wilson_miss_rate", std::to_string(fixed));
  EXPECT_LE(sequence, kSequenceAlpha);
  EXPECT_GT(fixed, 2 * kSequenceAlpha); // the negative control: peeking breaks a fixed-n interval
}

// Paired problems: each run is only-A with probability qa, only-B with qb, a tie otherwise.
struct PairedProblem {
  double qa, qb;
};

template <typename Check> double paired_rate(Check check, int problems, int block, int looks, bool null) {
  int hits = 0;
  for (int problem = 0; problem < problems; ++problem) {
    const double discordant = 0.02 + 0.6 * problem / (problems - 1);
    const double qa = null ? discordant / 2 : discordant * 0.7, qb = discordant - qa;
    RandomStream stream(2028, RandomPurpose::test, 1'000'000 + static_cast<std::uint64_t>(problem));
    PairedCounts counts;
    for (int look = 0; look < looks; ++look) {
      for (int r = 0; r < block; ++r) {
        const double u = stream.uniform();
        counts.add(u < qa, u >= qa && u < qa + qb);
      }
      if (check(counts, qa - qb)) {
        ++hits;
        break;
      }
    }
  }
  return static_cast<double>(hits) / problems;
}

TEST(ConfidenceSequenceTest, TheSequentialPairedTestRejectsATrueDifferenceOfZeroInAtMostFivePercent) {
  const double false_positives =
      paired_rate([](const PairedCounts& c, double) { return difference_excludes_zero(c); }, 1000, 20, 100, true);
  RecordProperty("paired_false_positive_rate", std::to_string(false_positives));
  EXPECT_LE(false_positives, kSequenceAlpha);
  // Under a true difference, the interval of the difference covers it at every look just as often.
  const double misses = paired_rate(
      [](const PairedCounts& c, double delta) {
        const Interval ci = difference_confidence_sequence(c);
        return delta < ci.low || delta > ci.high;
      },
      1000, 20, 100, false);
  RecordProperty("difference_miss_rate", std::to_string(misses));
  EXPECT_LE(misses, kSequenceAlpha);
  // And it has power: a difference of 0.4 × the discordant share is found in most problems.
  const double found =
      paired_rate([](const PairedCounts& c, double) { return difference_excludes_zero(c); }, 1000, 20, 100, false);
  EXPECT_GT(found, 0.5);
}

} // namespace
} // namespace hazsim
