#include "hazsim/core/rng.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <vector>

namespace hazsim {
namespace {

TEST(RandomStream, IsAPureFunctionOfKeyAndCounter) {
  RandomStream a(42, RandomPurpose::survival, 7, 3, 1);
  RandomStream b(42, RandomPurpose::survival, 7, 3, 1);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(a.next_u64(), b.next_u64());
  }
}

TEST(RandomStream, SeedPurposeAndCounterEachChangeTheStream) {
  const std::uint64_t base = RandomStream(42, RandomPurpose::survival, 7, 3, 1).next_u64();
  EXPECT_NE(base, RandomStream(43, RandomPurpose::survival, 7, 3, 1).next_u64());
  EXPECT_NE(base, RandomStream(42, RandomPurpose::image_choice, 7, 3, 1).next_u64());
  EXPECT_NE(base, RandomStream(42, RandomPurpose::survival, 8, 3, 1).next_u64());
  EXPECT_NE(base, RandomStream(42, RandomPurpose::survival, 7, 4, 1).next_u64());
  EXPECT_NE(base, RandomStream(42, RandomPurpose::survival, 7, 3, 2).next_u64());
}

TEST(RandomStream, KnownAnswerFromPhilox4x64) {
  // Philox4x64-10 with counter 0 and key 0 (Random123's published known-answer test vector).
  RandomStream stream(0, RandomPurpose::test, 0, 0, 0);
  EXPECT_EQ(stream.next_u64(), 0x16554d9eca36314cULL);
  EXPECT_EQ(stream.next_u64(), 0xdb20fe9d672d0fdcULL);
  EXPECT_EQ(stream.next_u64(), 0xd7e772cee186176bULL);
  EXPECT_EQ(stream.next_u64(), 0x7e68b68aec7ba23bULL);
}

TEST(RandomStream, UniformMomentsAndRange) {
  RandomStream stream(1, RandomPurpose::test);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double u = stream.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  // Mean 1/2 (sd of the mean 0.00065), variance 1/12.
  EXPECT_NEAR(sum / n, 0.5, 0.004);
  EXPECT_NEAR(sum_sq / n - (sum / n) * (sum / n), 1.0 / 12, 0.002);
}

TEST(RandomStream, NormalMoments) {
  RandomStream stream(2, RandomPurpose::test);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double z = stream.normal();
    sum += z;
    sum_sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.012);     // 5 sd of the mean
  EXPECT_NEAR(sum_sq / n, 1.0, 0.016);  // 5 sd of the second moment
}

TEST(RandomStream, BelowIsUniformOverSmallRanges) {
  RandomStream stream(3, RandomPurpose::test);
  std::array<int, 5> counts{};
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const auto value = stream.below(5);
    ASSERT_LT(value, 5u);
    ++counts[value];
  }
  for (int count : counts) {
    EXPECT_NEAR(count, n / 5, 5 * std::sqrt(n * 0.2 * 0.8));
  }
  EXPECT_THROW(stream.below(0), std::invalid_argument);
}

TEST(SampleWithoutReplacement, DistinctAndInRange) {
  RandomStream stream(4, RandomPurpose::test);
  for (std::uint32_t k = 0; k <= 10; ++k) {
    const auto sample = sample_without_replacement(stream, 10, k);
    ASSERT_EQ(sample.size(), k);
    EXPECT_EQ(std::set<std::uint32_t>(sample.begin(), sample.end()).size(), k);
    EXPECT_TRUE(std::all_of(sample.begin(), sample.end(), [](auto i) { return i < 10; }));
  }
  EXPECT_THROW(sample_without_replacement(stream, 3, 4), std::invalid_argument);
}

// The textbook partial Fisher–Yates over a full index list, kept here as the reference that the
// library's sparse version (few picks) must reproduce draw for draw.
std::vector<std::uint32_t> dense_reference(RandomStream& stream, std::uint32_t n, std::uint32_t k) {
  std::vector<std::uint32_t> list(n);
  std::iota(list.begin(), list.end(), 0u);
  for (std::uint32_t i = 0; i < k; ++i) {
    std::swap(list[i], list[i + static_cast<std::uint32_t>(stream.below(n - i))]);
  }
  list.resize(k);
  return list;
}

TEST(SampleWithoutReplacement, EqualsTheFullListShuffleForEverySizeAndLeavesTheStreamInStep) {
  // Sizes on both sides of the sparse limit, n = k included (every position gets swapped).
  for (std::uint32_t n : {1u, 2u, 5u, 17u, 33u, 40u, 300u, 5000u}) {
    for (std::uint32_t k = 0; k <= std::min(n, 40u); ++k) {
      for (std::uint64_t counter = 0; counter < 20; ++counter) {
        RandomStream library(counter, RandomPurpose::test);
        RandomStream reference(counter, RandomPurpose::test);
        std::vector<std::uint32_t> out{7, 7, 7}; // stale contents must not leak into the draw
        sample_without_replacement(library, n, k, out);
        ASSERT_EQ(out, dense_reference(reference, n, k)) << "n=" << n << " k=" << k;
        ASSERT_EQ(library.uniform(), reference.uniform()) << "n=" << n << " k=" << k;
      }
    }
  }
}

} // namespace
} // namespace hazsim
