// ExactSum against exact integer references: the cases naive summation gets wrong, rounding ties,
// subnormals, overflow, invalid inputs, independence of order and grouping, and serialisation.

#include "hazsim/core/exact_sum.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace hazsim {
namespace {

__extension__ typedef unsigned __int128 uint128;

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

ExactSum sum_of(const std::vector<double>& values) {
  ExactSum sum;
  for (const double x : values) {
    sum.add(x);
  }
  return sum;
}

double naive_sum(const std::vector<double>& values) {
  double sum = 0;
  for (const double x : values) {
    sum += x;
  }
  return sum;
}

// n rounded to the nearest double, ties to even, by hand: the yardstick for GCC's conversion.
double round_by_hand(uint128 n) {
  const int width = 128 - (static_cast<std::uint64_t>(n >> 64) != 0
                               ? std::countl_zero(static_cast<std::uint64_t>(n >> 64))
                               : 64 + std::countl_zero(static_cast<std::uint64_t>(n)));
  if (width <= 53) {
    return static_cast<double>(static_cast<std::uint64_t>(n));
  }
  const int dropped = width - 53;
  auto kept = static_cast<std::uint64_t>(n >> dropped);
  const uint128 rest = n & ((uint128{1} << dropped) - 1);
  const uint128 half = uint128{1} << (dropped - 1);
  if (rest > half || (rest == half && (kept & 1) != 0)) {
    ++kept; // 2⁵³ at most: still exact as a double
  }
  return std::ldexp(static_cast<double>(kept), dropped);
}

// x · 2^scale as an integer; the test's values are chosen so that it is one, which this checks.
uint128 scaled_integer(double x, int scale) {
  const double scaled = std::ldexp(x, scale);
  EXPECT_LT(scaled, std::ldexp(1.0, 128));
  const auto high = static_cast<std::uint64_t>(std::ldexp(scaled, -64));
  const double low = scaled - std::ldexp(static_cast<double>(high), 64);
  const auto integer = (uint128{high} << 64) + static_cast<std::uint64_t>(low);
  EXPECT_EQ(static_cast<double>(integer), scaled) << "not an integer multiple of 2^-" << scale;
  return integer;
}

// The correctly rounded double of sum · 2^-scale: the conversion rounds, and the ldexp is exact
// whenever its result is a normal double, as every one here is.
double reference(uint128 sum, int scale) { return std::ldexp(static_cast<double>(sum), -scale); }

// k · 2⁻³⁰ for a random k below 2⁶⁰ with at most 53 significant bits (so that it is a double).
double random_fixed_point(std::mt19937_64& random) {
  const int bits_dropped = static_cast<int>(random() % 53); // significand of 53 − dropped bits
  const std::uint64_t significand = random() >> (11 + bits_dropped);
  const int shift = static_cast<int>(random() % static_cast<std::uint64_t>(8 + bits_dropped));
  return std::ldexp(static_cast<double>(significand << shift), -30);
}

TEST(ExactSumReference, Int128ConversionRoundsToNearestEven) {
  const uint128 two53 = uint128{1} << 53;
  const uint128 two64 = uint128{1} << 64;
  EXPECT_EQ(static_cast<double>(two53 + 1), 0x1p53);                          // tie, to even
  EXPECT_EQ(static_cast<double>(two53 + 3), 0x1p53 + 4);                      // tie, to even
  EXPECT_EQ(static_cast<double>(two64 + (1 << 11)), 0x1p64);                  // tie, to even
  EXPECT_EQ(static_cast<double>(two64 + (1 << 11) + 1), 0x1p64 + 0x1p12);     // just above
  EXPECT_EQ(static_cast<double>(two64 + 3 * (1 << 11)), 0x1p64 + 0x1p13);     // tie, to even
  EXPECT_EQ(static_cast<double>(two64 + (1 << 11) - 1), 0x1p64);              // just below
  EXPECT_EQ(static_cast<double>(~uint128{0}), 0x1p128);
  std::mt19937_64 random(20240611);
  for (int i = 0; i < 100000; ++i) {
    const uint128 n = ((uint128{random()} << 64) | random()) >> (random() % 128);
    // Force ties and near-ties: clear or set the bits below the rounding bit now and then.
    const uint128 shaped = i % 3 == 0 ? n & ~((uint128{1} << (random() % 64)) - 1) : n;
    ASSERT_EQ(bits(static_cast<double>(shaped)), bits(round_by_hand(shaped))) << i;
  }
}

TEST(ExactSum, GetsRightWhatNaiveSummationGetsWrong) {
  const std::vector<double> two_ones{0x1p53, 1.0, 1.0};
  EXPECT_EQ(naive_sum(two_ones), 0x1p53);
  EXPECT_EQ(sum_of(two_ones).value(), 0x1p53 + 2);

  std::vector<double> many_ones{1e16};
  many_ones.resize(10001, 1.0);
  EXPECT_EQ(naive_sum(many_ones), 1e16); // 1e16 + 1 is a tie that rounds back to 1e16
  EXPECT_EQ(sum_of(many_ones).value(), 1e16 + 1e4);

  // 0.1 = 0x1999999999999A · 2⁻⁵⁶; ten of them are 10 · 0x1999999999999A · 2⁻⁵⁶ exactly,
  // 1.000000000000000055…, whose nearest double is 1.
  const std::vector<double> tenths(10, 0.1);
  const uint128 exact = 10 * scaled_integer(0.1, 56);
  EXPECT_EQ(exact, uint128{10} * 0x1999999999999A);
  EXPECT_EQ(reference(exact, 56), 1.0);
  EXPECT_EQ(sum_of(tenths).value(), 1.0);
  EXPECT_NE(naive_sum(tenths), 1.0);
}

TEST(ExactSum, RoundsTiesToEvenAndAboveTiesUp) {
  EXPECT_EQ(sum_of({0x1p53, 1.0}).value(), 0x1p53);                        // tie, even below
  EXPECT_EQ(sum_of({0x1p53, 3.0}).value(), 0x1p53 + 4);                    // tie, even above
  EXPECT_EQ(sum_of({0x1p53, 1.0, 0x1p-10}).value(), 0x1p53 + 2);           // just above the tie
  EXPECT_EQ(sum_of({0x1p53, 1.0, 0x1p-1074}).value(), 0x1p53 + 2);         // sticky far below
  EXPECT_EQ(sum_of({0x1p53, 0.5, 0.25, 0x1p-1074}).value(), 0x1p53);       // just below the tie
  EXPECT_EQ(sum_of({0x1p100, 0x1p47}).value(), 0x1p100);                   // tie in a high digit
  EXPECT_EQ(sum_of({0x1p100, 0x1p47, 0x1p-1000}).value(), 0x1p100 + 0x1p48);
  EXPECT_EQ(sum_of({1.0, 0x1p-53}).value(), 1.0);
  EXPECT_EQ(sum_of({1.0 + 0x1p-52, 0x1p-53}).value(), 1.0 + 0x1p-51);
  EXPECT_EQ(bits(ExactSum().value()), bits(0.0));
}

TEST(ExactSum, SingleValuesComeBackUnchanged) {
  std::mt19937_64 random(7);
  for (int i = 0; i < 100000; ++i) {
    const double x = std::bit_cast<double>(random() >> 1); // any non-negative pattern
    if (!std::isfinite(x)) {
      continue;
    }
    ExactSum sum;
    sum.add(x);
    ASSERT_EQ(bits(sum.value()), bits(x)) << x;
  }
}

TEST(ExactSum, SumsSubnormalsAndCrossesIntoTheNormalRange) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(sum_of(std::vector<double>(1000, tiny)).value(), 1000 * tiny);
  const double largest_subnormal = DBL_MIN - tiny;
  EXPECT_EQ(sum_of({largest_subnormal, tiny}).value(), DBL_MIN);
  EXPECT_EQ(sum_of({largest_subnormal, 3 * tiny}).value(), DBL_MIN + 2 * tiny);
  EXPECT_EQ(sum_of({DBL_MIN / 2, DBL_MIN / 4, DBL_MIN / 4}).value(), DBL_MIN);
  EXPECT_EQ(sum_of({largest_subnormal, largest_subnormal, largest_subnormal}).value(), 3 * largest_subnormal);
  // (2⁵³ + 1) · 2⁻¹⁰⁷⁴ is no longer exact: the tie goes to the even 2⁵³ · 2⁻¹⁰⁷⁴ = 2⁻¹⁰²¹.
  EXPECT_EQ(sum_of({0x1p-1021, tiny}).value(), 0x1p-1021);
  EXPECT_EQ(sum_of({0x1p-1021, tiny, tiny, tiny}).value(), 0x1p-1021 + 4 * tiny);
}

TEST(ExactSum, OverflowsToInfinityExactlyFromHalfAnUlpAboveTheLargestDouble) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(sum_of({DBL_MAX, DBL_MAX}).value(), inf);
  EXPECT_TRUE(sum_of({DBL_MAX, DBL_MAX}).is_number()); // too large for a double, still exact
  // ulp(DBL_MAX) = 2⁹⁷¹: below half of it the sum rounds to DBL_MAX, at half (a tie, DBL_MAX's
  // significand being odd) and above to infinity.
  EXPECT_EQ(sum_of({DBL_MAX, 0x1p969}).value(), DBL_MAX);
  EXPECT_EQ(sum_of({DBL_MAX, std::nextafter(0x1p970, 0.0)}).value(), DBL_MAX);
  EXPECT_EQ(sum_of({DBL_MAX, 0x1p969, 0x1p968, 1.0}).value(), DBL_MAX);
  EXPECT_EQ(sum_of({DBL_MAX, 0x1p970}).value(), inf);
  EXPECT_EQ(sum_of({DBL_MAX, 0x1p969, 0x1p969}).value(), inf);
  EXPECT_EQ(sum_of({DBL_MAX, std::nextafter(0x1p970, 0.0), 0x1p916, 0x1p-1074}).value(), DBL_MAX);
  EXPECT_EQ(sum_of({DBL_MAX, std::nextafter(0x1p970, 0.0), 0x1p917}).value(), inf); // 2⁹⁷⁰ again
  // 2⁷⁸ copies of DBL_MAX still fit the digits; 2⁷⁹ do not, which leaves no number at all.
  ExactSum doubled = sum_of({DBL_MAX});
  for (int i = 0; i < 78; ++i) {
    doubled += doubled;
  }
  EXPECT_TRUE(doubled.is_number());
  EXPECT_EQ(doubled.value(), inf);
  doubled += doubled;
  EXPECT_FALSE(doubled.is_number());
  EXPECT_TRUE(std::isnan(doubled.value()));
}

TEST(ExactSum, NaNsInfinitiesAndNegativeValuesLeaveNoNumber) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double tiny = std::numeric_limits<double>::denorm_min();
  for (const double bad : {nan, -nan, inf, -inf, -1.0, -tiny, -DBL_MAX}) {
    ExactSum sum = sum_of({1.0, 2.0});
    sum.add(bad);
    sum.add(3.0); // later values do not bring the number back
    EXPECT_FALSE(sum.is_number()) << bad;
    EXPECT_TRUE(std::isnan(sum.value())) << bad;
    EXPECT_THROW((void)sum.digits(), std::logic_error);
  }
  ExactSum negative_zero = sum_of({-0.0});
  EXPECT_TRUE(negative_zero.is_number());
  EXPECT_EQ(bits(negative_zero.value()), bits(0.0));
  EXPECT_EQ(sum_of({1.0, -0.0}).value(), 1.0);

  const ExactSum bad = sum_of({1.0, -1.0});
  ExactSum good = sum_of({1.0});
  ExactSum merged_into_good = good;
  merged_into_good += bad;
  EXPECT_FALSE(merged_into_good.is_number());
  ExactSum merged_into_bad = bad;
  merged_into_bad += good;
  EXPECT_FALSE(merged_into_bad.is_number());
  EXPECT_TRUE(std::isnan(merged_into_bad.value()));
  // Equality compares states: no number equals no number, and never a number.
  EXPECT_EQ(merged_into_good, bad);
  EXPECT_NE(good, bad);
  EXPECT_NE(bad, good);
}

// Values over most of the exponent range, subnormals and zeros (underflowed ldexp) included.
std::vector<double> wide_random_values(std::mt19937_64& random, std::size_t count) {
  std::uniform_real_distribution<double> significand(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(-1090, 1000);
  std::vector<double> values(count);
  for (double& x : values) {
    x = std::ldexp(significand(random), exponent(random));
  }
  return values;
}

// The sum of `values` cut into blocks at random places, the blocks summed apart and merged in a
// random order, as blocks of runs from different ranks would be.
ExactSum merged_in_random_blocks(const std::vector<double>& values, std::mt19937_64& random) {
  std::vector<ExactSum> blocks;
  for (std::size_t start = 0; start < values.size();) {
    const std::size_t end = std::min(values.size(), start + 1 + random() % 200);
    blocks.push_back(sum_of(std::vector<double>(values.begin() + start, values.begin() + end)));
    start = end;
  }
  std::shuffle(blocks.begin(), blocks.end(), random);
  // Merge pairwise, a tree of random shape, until one sum is left.
  while (blocks.size() > 1) {
    const std::size_t i = random() % (blocks.size() - 1);
    blocks[i] += blocks[i + 1];
    blocks.erase(blocks.begin() + static_cast<std::ptrdiff_t>(i) + 1);
  }
  return blocks.front();
}

TEST(ExactSum, DoesNotDependOnOrderOrGrouping) {
  std::mt19937_64 random(42);
  std::vector<double> values = wide_random_values(random, 5000);
  // Small values that move the last bits of a naive sum of the largest ones.
  for (int i = 0; i < 3000; ++i) {
    values.push_back(std::ldexp(static_cast<double>(random() >> 11), 900 + static_cast<int>(random() % 20)));
  }
  const ExactSum first = sum_of(values);
  const double first_value = first.value();
  ASSERT_TRUE(std::isfinite(first_value));
  bool naive_sums_differ = false;
  for (int order = 0; order < 6; ++order) {
    std::shuffle(values.begin(), values.end(), random);
    const ExactSum shuffled = sum_of(values);
    EXPECT_EQ(bits(shuffled.value()), bits(first_value)) << order;
    EXPECT_EQ(shuffled, first);
    EXPECT_EQ(shuffled.digits(), first.digits());
    const ExactSum grouped = merged_in_random_blocks(values, random);
    EXPECT_EQ(bits(grouped.value()), bits(first_value)) << order;
    EXPECT_EQ(grouped, first);
    naive_sums_differ = naive_sums_differ || naive_sum(values) != first_value;
  }
  EXPECT_TRUE(naive_sums_differ) << "the data should be hard enough that naive order matters";
  ExactSum one_more = first;
  one_more.add(0x1p-1074);
  EXPECT_NE(one_more, first); // equality sees the last bit of N, which no double shows
  EXPECT_EQ(one_more.value(), first_value);
}

TEST(ExactSum, MatchesAnExactIntegerReference) {
  std::mt19937_64 random(1234);
  ExactSum sum;
  uint128 exact = 0;
  for (int i = 1; i <= 20000; ++i) {
    const double x = random_fixed_point(random);
    sum.add(x);
    exact += scaled_integer(x, 30);
    if (i % 97 == 0 || i < 50) {
      ASSERT_EQ(bits(sum.value()), bits(reference(exact, 30))) << i;
    }
  }
  EXPECT_EQ(bits(sum.value()), bits(reference(exact, 30)));
}

// The digits of N = sum · 2^(1074 − scale), least significant first.
std::array<std::uint32_t, ExactSum::kDigits> digits_of(uint128 sum, int scale) {
  const int position = 1074 - scale;
  const int digit = position / 32;
  const uint128 low = sum << (position % 32);
  std::array<std::uint32_t, ExactSum::kDigits> digits{};
  for (int i = 0; i < 4; ++i) {
    digits[digit + i] = static_cast<std::uint32_t>(low >> (32 * i));
  }
  if (position % 32 != 0) {
    digits[digit + 4] = static_cast<std::uint32_t>(sum >> (128 - position % 32));
  }
  return digits;
}

TEST(ExactSum, DigitsRoundTripEvenWithCarriesPending) {
  // 0xFFFFFFFF · 2⁻¹⁰⁷⁴ adds 0xFFFFFFFF to digit 0 each time: three million of them leave
  // carries pending (3·10⁶ is not a multiple of kAddsBetweenCarries).
  static_assert(3000000 % ExactSum::kAddsBetweenCarries != 0);
  const double all_ones = std::ldexp(0xFFFFFFFF, -1074);
  ExactSum sum;
  for (int i = 0; i < 3000000; ++i) {
    sum.add(all_ones);
  }
  const uint128 exact = uint128{3000000} * 0xFFFFFFFF;
  EXPECT_EQ(sum.digits(), digits_of(exact, 1074));
  const ExactSum copy = ExactSum::from_digits(sum.digits());
  EXPECT_EQ(copy, sum);
  EXPECT_EQ(copy.digits(), sum.digits());
  EXPECT_EQ(bits(copy.value()), bits(sum.value()));
  EXPECT_EQ(bits(sum.value()), bits(reference(exact, 1074)));

  // Any digits come back as they went, the largest ones too (a sum far past DBL_MAX).
  std::array<std::uint32_t, ExactSum::kDigits> full{};
  full.fill(0xFFFFFFFF);
  EXPECT_EQ(ExactSum::from_digits(full).digits(), full);
  EXPECT_EQ(ExactSum::from_digits(full).value(), std::numeric_limits<double>::infinity());
  ExactSum one_tiny;
  one_tiny.add(0x1p-1074);
  std::array<std::uint32_t, ExactSum::kDigits> one{};
  one[0] = 1;
  EXPECT_EQ(ExactSum::from_digits(one), one_tiny);

  const std::vector<std::uint32_t> too_few(ExactSum::kDigits - 1), too_many(ExactSum::kDigits + 1);
  EXPECT_THROW((void)ExactSum::from_digits(too_few), std::invalid_argument);
  EXPECT_THROW((void)ExactSum::from_digits(too_many), std::invalid_argument);
  EXPECT_THROW((void)ExactSum::from_digits({}), std::invalid_argument);
}

TEST(ExactSum, LazyCarriesStayExactPastManyAdditions) {
  // (2⁵³ − 1) · 2⁻¹⁹ puts its 53 one bits at N's bits 1055 … 1107: pieces 0x80000000, 0xFFFFFFFF
  // and 0xFFFFF, the heaviest a chunk can receive, added again and again between propagations.
  const double heavy = std::ldexp(0x1p53 - 1, -19);
  std::mt19937_64 random(99);
  const int count = 3 * static_cast<int>(ExactSum::kAddsBetweenCarries) + 12345;
  ExactSum sum;
  uint128 exact = 0;
  for (int i = 0; i < count; ++i) {
    const double x = i % 2 == 0 ? heavy : random_fixed_point(random);
    sum.add(x);
    exact += scaled_integer(x, 30);
  }
  ASSERT_LT(exact, uint128{1} << 100);
  EXPECT_EQ(sum.digits(), digits_of(exact, 30));
  EXPECT_EQ(bits(sum.value()), bits(reference(exact, 30)));

  // Two sums each one addition short of propagating, merged: the chunks carry both backlogs.
  const int backlog = static_cast<int>(ExactSum::kAddsBetweenCarries) - 1;
  ExactSum a;
  ExactSum b;
  for (int i = 0; i < backlog; ++i) {
    a.add(heavy);
    b.add(heavy);
  }
  a += b;
  a += b;
  const uint128 three_backlogs = 3 * static_cast<uint128>(backlog) * scaled_integer(heavy, 30);
  EXPECT_EQ(a.digits(), digits_of(three_backlogs, 30));
  EXPECT_EQ(bits(a.value()), bits(reference(three_backlogs, 30)));
}

} // namespace
} // namespace hazsim
