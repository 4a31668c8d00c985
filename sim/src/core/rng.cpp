#include "hazsim/core/rng.hpp"

#include <Random123/philox.h>

#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

namespace hazsim {
namespace {
__extension__ typedef unsigned __int128 uint128; // GCC and Clang on 64-bit targets
}

RandomStream::RandomStream(std::uint64_t seed, RandomPurpose purpose, std::uint64_t a, std::uint64_t b,
                           std::uint64_t c)
    : key_{seed, static_cast<std::uint64_t>(purpose)}, counter_{a, b, c, 0} {}

void RandomStream::refill() {
  const r123::Philox4x64::ctr_type counter = {{counter_[0], counter_[1], counter_[2], counter_[3]}};
  const r123::Philox4x64::key_type key = {{key_[0], key_[1]}};
  const auto random = r123::Philox4x64()(counter, key);
  for (int i = 0; i < 4; ++i) {
    block_[i] = random.v[i];
  }
  ++counter_[3];
  used_ = 0;
}

std::uint64_t RandomStream::next_u64() {
  if (used_ == 4) {
    refill();
  }
  return block_[used_++];
}

double RandomStream::uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

std::uint64_t RandomStream::below(std::uint64_t n) {
  if (n == 0) {
    throw std::invalid_argument("RandomStream::below(0)");
  }
  // Lemire, "Fast random integer generation in an interval" (2019).
  uint128 product = static_cast<uint128>(next_u64()) * n;
  auto low = static_cast<std::uint64_t>(product);
  if (low < n) {
    const std::uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      product = static_cast<uint128>(next_u64()) * n;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

double RandomStream::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double u1 = 1.0 - uniform(); // in (0, 1], so the logarithm is finite
  const double u2 = uniform();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * std::numbers::pi * u2;
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

std::vector<std::uint32_t> sample_without_replacement(RandomStream& stream, std::uint32_t n, std::uint32_t k) {
  std::vector<std::uint32_t> pool;
  sample_without_replacement(stream, n, k, pool);
  return pool;
}

void sample_without_replacement(RandomStream& stream, std::uint32_t n, std::uint32_t k, std::vector<std::uint32_t>& out) {
  if (k > n) {
    throw std::invalid_argument("sample_without_replacement: k > n");
  }
  constexpr std::uint32_t kSparseLimit = 32;
  if (k > kSparseLimit) {
    // Many picks: shuffle a full index list (O(n)).
    out.resize(n);
    std::iota(out.begin(), out.end(), 0u);
    for (std::uint32_t i = 0; i < k; ++i) {
      const auto j = i + static_cast<std::uint32_t>(stream.below(n - i));
      std::swap(out[i], out[j]);
    }
    out.resize(k);
    return;
  }
  // Few picks (a handful of words out of hundreds): the same Fisher–Yates swaps, but the list is
  // virtual: position p holds p unless a swap moved another value there, and only those moved
  // positions are stored (at most k). Same draws from the stream, same indices, O(k²) not O(n).
  std::array<std::pair<std::uint32_t, std::uint32_t>, kSparseLimit> moved{}; // (position, value)
  std::size_t moved_count = 0;
  const auto value_at = [&](std::uint32_t position) {
    for (std::size_t m = 0; m < moved_count; ++m) {
      if (moved[m].first == position) return moved[m].second;
    }
    return position;
  };
  out.clear();
  for (std::uint32_t i = 0; i < k; ++i) {
    const auto j = i + static_cast<std::uint32_t>(stream.below(n - i));
    const std::uint32_t picked = value_at(j);
    out.push_back(picked);
    if (j != i) {
      // Position i is never read again (later draws start above it): only j needs updating.
      const std::uint32_t displaced = value_at(i);
      std::size_t m = 0;
      while (m < moved_count && moved[m].first != j) ++m;
      if (m == moved_count) ++moved_count;
      moved[m] = {j, displaced};
    }
  }
}

} // namespace hazsim
