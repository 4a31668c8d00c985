#pragma once
//! \file stats.hpp
//! The statistics of a sweep: success rates with Wilson score intervals, and paired comparisons of
//! two cells over the same runs with the exact McNemar test.

#include <cstdint>
#include <optional>
#include <span>

namespace hazsim {

//! z of a two-sided 95 % interval: Φ⁻¹(0.975).
inline constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double low = 0;
  double high = 0;
};

//! The Wilson score interval of a binomial proportion (successes of n trials); [0, 1] for n = 0.
//! Unlike the Wald interval it stays inside [0, 1] and keeps its coverage near 0 and 1, where the
//! success rates of the hardest and easiest cells lie.
Interval wilson_interval(std::uint64_t successes, std::uint64_t n, double z = kZ95);

//! The four counts of a paired comparison of cell A with baseline B over the same runs.
struct PairedCounts {
  std::uint64_t both = 0;          //!< A and B succeed
  std::uint64_t only_cell = 0;     //!< A succeeds, B fails (discordant)
  std::uint64_t only_baseline = 0; //!< B succeeds, A fails (discordant)
  std::uint64_t neither = 0;
  std::uint64_t total() const { return both + only_cell + only_baseline + neither; }
  //! Counts one run in which A did (`cell`) or did not succeed, and B did (`baseline`) or did not.
  void add(bool cell, bool baseline) {
    (cell ? (baseline ? both : only_cell) : (baseline ? only_baseline : neither)) += 1;
  }
  PairedCounts& operator+=(const PairedCounts& other) {
    both += other.both;
    only_cell += other.only_cell;
    only_baseline += other.only_baseline;
    neither += other.neither;
    return *this;
  }
  bool operator==(const PairedCounts&) const = default;
};

struct PairedComparison {
  double difference = 0;        //!< rate(A) − rate(B) = (only_cell − only_baseline) / n
  Interval difference_interval; //!< 95 % Wald interval of the paired difference
  double mcnemar_p = 1;         //!< exact two-sided McNemar p-value
};

//! The exact McNemar test: under H0 the discordant pairs split Binomial(b + c, ½), and
//! p = min(1, 2 · P(X ≤ min(b, c))) — computed with Boost.Math's binomial CDF (regularised
//! incomplete beta), accurate for any count. p = 1 when there are no discordant pairs.
double mcnemar_exact_p(std::uint64_t only_cell, std::uint64_t only_baseline);

PairedComparison compare_paired(const PairedCounts& counts, double z = kZ95);

//! A mean with its 95 % normal-approximation interval (mean ± z · s / √n, s the sample standard
//! deviation): for paired differences that are not 0/1, such as a run's gain averaged over τ.
struct MeanEstimate {
  double mean = 0;
  Interval interval;
};
//! The estimate over `values`; a zero-width interval at the mean for fewer than two values.
MeanEstimate mean_with_interval(std::span<const double> values, double z = kZ95);

//! R = mean(a) / mean(b) over paired values a_i, b_i, with its 95 % delta-method interval:
//! Var R ≈ (Var ā − 2R Cov(ā, b̄) + R² Var b̄) / b̄². Sound when b̄ is many standard errors from 0;
//! nothing when b̄ is 0 or the spans differ in size or hold fewer than two values.
std::optional<MeanEstimate> ratio_of_means(std::span<const double> a, std::span<const double> b, double z = kZ95);

} // namespace hazsim
