#include "hazsim/core/confidence_sequence.hpp"

#include <boost/math/tools/roots.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace hazsim {
namespace {

constexpr double kMixture = 0.5; // the Dirichlet(½, …) mixture's concentration

// log ∫ Πᵢ θ(xᵢ) dDirichlet(θ; ½, …): the mixture's probability of the observed counts (in the
// order seen; any order gives the same value).
double log_mixture_probability(std::initializer_list<double> counts) {
  double total = 0, log_p = 0;
  for (double n : counts) {
    log_p += std::lgamma(kMixture + n) - std::lgamma(kMixture);
    total += n;
  }
  const double concentration = kMixture * static_cast<double>(counts.size());
  return log_p + std::lgamma(concentration) - std::lgamma(concentration + total);
}

// n · log q, with 0 · log 0 = 0 (an outcome never seen costs nothing at q = 0).
double weighted_log(double n, double q) { return n == 0 ? 0.0 : n * std::log(q); }

// The root of a function that changes sign on [low, high], to double precision.
template <typename Function> double root_between(Function f, double low, double high) {
  boost::math::tools::eps_tolerance<double> tolerance(52);
  std::uintmax_t iterations = 200;
  const auto [a, b] = boost::math::tools::bisect(f, low, high, tolerance, iterations);
  return 0.5 * (a + b);
}

// The paired counts as the three outcomes' counts: only A, only B, and the ties.
struct Trinomial {
  double a, b, tie, n;
  explicit Trinomial(const PairedCounts& c)
      : a(static_cast<double>(c.only_cell)), b(static_cast<double>(c.only_baseline)),
        tie(static_cast<double>(c.both + c.neither)), n(static_cast<double>(c.total())) {}
};

// max over the distributions q with q_A − q_B = Δ of Σ n_j log q_j. With q_A = (s + Δ)/2,
// q_B = (s − Δ)/2 and q_tie = 1 − s, the log-likelihood is concave in s ∈ [|Δ|, 1]; its stationary
// point solves n s² − (a + b + Δ(a − b)) s − Δ(b − a) − tie·Δ² = 0, the larger root (clipped).
double profile_log_likelihood(const Trinomial& t, double delta) {
  const double linear = t.a + t.b + delta * (t.a - t.b);
  const double constant = delta * (t.b - t.a) + t.tie * delta * delta;
  const double discriminant = std::max(0.0, linear * linear + 4 * t.n * constant);
  const double s = std::clamp((linear + std::sqrt(discriminant)) / (2 * t.n), std::abs(delta), 1.0);
  return weighted_log(t.a, (s + delta) / 2) + weighted_log(t.b, (s - delta) / 2) + weighted_log(t.tie, 1 - s);
}

} // namespace

Interval rate_confidence_sequence(std::uint64_t successes, std::uint64_t n, double alpha) {
  if (n == 0) {
    return {0, 1};
  }
  const double s = static_cast<double>(successes), f = static_cast<double>(n - successes);
  // m is in the sequence while log M_n(m) = log mixture − S log m − F log(1 − m) < log(1/α): a
  // convex function of m, lowest at the observed rate, where it is below the level.
  const double level = log_mixture_probability({s, f}) + std::log(alpha);
  const auto outside = [&](double m) { return level - weighted_log(s, m) - weighted_log(f, 1 - m); };
  const double rate = s / static_cast<double>(n);
  Interval interval{0, 1};
  if (successes > 0) { // outside(0) is +∞ with a success, and negative without
    interval.low = root_between(outside, 0.0, rate);
  }
  if (successes < n) {
    interval.high = root_between(outside, rate, 1.0);
  }
  return interval;
}

Interval difference_confidence_sequence(const PairedCounts& counts, double alpha) {
  if (counts.total() == 0) {
    return {-1, 1};
  }
  const Trinomial t(counts);
  const double level = log_mixture_probability({t.a, t.b, t.tie}) + std::log(alpha);
  // Δ is in the sequence while the best q with that Δ is: profile_log_likelihood is concave in Δ.
  const auto outside = [&](double delta) { return level - profile_log_likelihood(t, delta); };
  const double estimate = (t.a - t.b) / t.n;
  Interval interval{-1, 1};
  // At ±1 a single outcome has all the mass: outside unless every run was that outcome.
  if (outside(-1.0) > 0) {
    interval.low = root_between(outside, -1.0, estimate);
  }
  if (outside(1.0) > 0) {
    interval.high = root_between(outside, estimate, 1.0);
  }
  return interval;
}

bool difference_excludes_zero(const PairedCounts& counts, double alpha) {
  if (counts.total() == 0) {
    return false;
  }
  const Trinomial t(counts);
  return log_mixture_probability({t.a, t.b, t.tie}) - profile_log_likelihood(t, 0.0) >= std::log(1 / alpha);
}

double sequence_half_width(std::uint64_t successes, std::uint64_t n, double alpha) {
  const Interval interval = rate_confidence_sequence(successes, n, alpha);
  const double rate = n ? static_cast<double>(successes) / static_cast<double>(n) : 0.5;
  return std::max(rate - interval.low, interval.high - rate);
}

double difference_half_width(const PairedCounts& counts, double alpha) {
  if (counts.total() == 0) {
    return 1;
  }
  const Interval interval = difference_confidence_sequence(counts, alpha);
  const double difference = compare_paired(counts).difference;
  return std::max(difference - interval.low, interval.high - difference);
}

namespace {

// The least even n in [2, 2⁴⁰] whose half-width at rate ½ is at most `target` (both widths fall
// as n grows).
template <typename HalfWidth> std::uint64_t fewest_even_runs(HalfWidth half_width, double target) {
  std::uint64_t low = 1, high = std::uint64_t{1} << 39; // in pairs of runs
  while (low < high) {
    const std::uint64_t middle = low + (high - low) / 2;
    if (half_width(2 * middle) <= target) {
      high = middle;
    } else {
      low = middle + 1;
    }
  }
  return 2 * low;
}

} // namespace

// The widest half-width over every success count of n runs. Not at n/2 exactly: the far side of
// a rate a little off ½ reaches further (at n = 9,762, 0.020006 at rate 0.487 against 0.019998 at
// ½). It rises from k = 0 to its peak and is symmetric in k ↔ n − k, so a ternary search over
// [0, n/2] finds the peak, and a look at its neighbours covers a plateau of a few counts.
double widest_half_width(std::uint64_t n, double alpha) {
  const auto width = [&](std::uint64_t k) { return sequence_half_width(k, n, alpha); };
  std::uint64_t low = 0, high = n / 2;
  while (high - low > 2) {
    const std::uint64_t a = low + (high - low) / 3, b = high - (high - low) / 3;
    if (width(a) < width(b)) {
      low = a + 1;
    } else {
      high = b;
    }
  }
  double widest = 0;
  for (std::uint64_t k = low >= 4 ? low - 4 : 0; k <= std::min(high + 4, n); ++k) {
    widest = std::max(widest, width(k));
  }
  return widest;
}

std::uint64_t sequence_runs_for(double half_width, double alpha) {
  return fewest_even_runs([alpha](std::uint64_t n) { return widest_half_width(n, alpha); }, half_width);
}

std::uint64_t fixed_runs_for(double half_width, double z) {
  return fewest_even_runs(
      [z](std::uint64_t n) {
        const Interval interval = wilson_interval(n / 2, n, z);
        return std::max(0.5 - interval.low, interval.high - 0.5);
      },
      half_width);
}

} // namespace hazsim
