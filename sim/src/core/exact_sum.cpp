#include "hazsim/core/exact_sum.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace hazsim {
namespace {

__extension__ typedef unsigned __int128 uint128; // GCC and Clang on 64-bit targets

constexpr std::uint64_t kDigitMask = 0xFFFF'FFFF;
constexpr std::uint64_t kNegativeZeroBits = 0x8000'0000'0000'0000;
constexpr std::uint64_t kInfinityBits = 0x7FF0'0000'0000'0000;
constexpr std::uint64_t kExactBelow = std::uint64_t{1} << 53; // N below 2⁵³ is a double's exact pattern

// The capacity claimed in the header: 2⁶⁴ additions of the largest double, (2⁵³ − 1) · 2²⁰⁴⁵.
static_assert(ExactSum::kDigits * 32 >= 53 + 2045 + 64);
// A chunk holds less than (pending + 1) · 2³², pending reaching at most 2 · kAddsBetweenCarries − 1
// in a merge, and normalising adds a carry below 2³² to it: all of it must stay below 2⁶⁴.
static_assert(2 * std::uint64_t{ExactSum::kAddsBetweenCarries} + 1 < (std::uint64_t{1} << 32));

// The double nearest N, ties to even, N having its most significant non-zero digit at `top` and
// at least 54 bits (smaller N are exact). Rounds N itself: N · 2⁻¹⁰⁷⁴ differs from it only by
// the power of two, which the exponent absorbs.
double round_to_double(const std::array<std::uint32_t, ExactSum::kDigits>& digits, std::size_t top) {
  // The four most significant digits hold 97 to 128 bits, enough for the 53 kept, the rounding
  // bit and part of the rest; the digits below only tell whether the rest is zero.
  uint128 window = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    window = (window << 32) | (top >= i ? digits[top - i] : 0);
  }
  bool below_window = false;
  for (std::size_t i = 0; i + 4 <= top; ++i) {
    below_window = below_window || digits[i] != 0;
  }
  const auto top_width = static_cast<std::size_t>(std::bit_width(digits[top]));
  const std::size_t dropped = 96 + top_width - 53; // 44 … 75 bits of the window below the 53 kept
  auto significand = static_cast<std::uint64_t>(window >> dropped);
  const uint128 rest = window & ((uint128{1} << dropped) - 1);
  const uint128 half = uint128{1} << (dropped - 1);
  if (rest > half || (rest == half && (below_window || (significand & 1) != 0))) {
    ++significand; // may reach 2⁵³: the addition below then carries into the exponent, as it should
  }
  // N ≈ significand · 2^shift, i.e. the value is significand · 2^(shift − 1074) with the hidden bit
  // in the significand: biased exponent shift + 1, so the pattern is (shift << 52) + significand.
  const std::uint64_t shift = 32 * top + top_width - 53;
  const std::uint64_t bits = (shift << 52) + significand; // shift ≤ 2123: no wrap
  // Rounding with an unbounded exponent and overflowing when the result reaches 2¹⁰²⁴ is IEEE's
  // rule; every pattern from +infinity's up means such a result.
  return bits >= kInfinityBits ? std::numeric_limits<double>::infinity() : std::bit_cast<double>(bits);
}

} // namespace

void ExactSum::reject(std::uint64_t bits) {
  // −0.0 is the one value with the sign bit set that is not negative: it adds nothing.
  if (bits != kNegativeZeroBits) {
    number_ = false;
  }
}

void ExactSum::propagate_carries() {
  std::uint64_t carry = 0;
  for (std::uint64_t& chunk : chunks_) {
    const std::uint64_t total = chunk + carry;
    chunk = total & kDigitMask;
    carry = total >> 32;
  }
  // A carry out of the top digit would be lost: the sum is past what the digits hold.
  if (carry != 0) {
    number_ = false;
  }
  pending_ = 0;
}

bool ExactSum::normalised(std::array<std::uint32_t, kDigits>& out) const {
  if (!number_) {
    return false;
  }
  std::uint64_t carry = 0;
  for (std::size_t i = 0; i < kDigits; ++i) {
    const std::uint64_t total = chunks_[i] + carry;
    out[i] = static_cast<std::uint32_t>(total);
    carry = total >> 32;
  }
  return carry == 0;
}

bool ExactSum::is_number() const {
  std::array<std::uint32_t, kDigits> digits{};
  return normalised(digits);
}

ExactSum& ExactSum::operator+=(const ExactSum& other) {
  number_ = number_ && other.number_;
  for (std::size_t i = 0; i < kDigits; ++i) {
    chunks_[i] += other.chunks_[i];
  }
  // Both chunks were below (pending + 1) · 2³²: their sum is below (both pendings + 2) · 2³².
  pending_ += other.pending_ + 1;
  if (pending_ >= kAddsBetweenCarries) {
    propagate_carries();
  }
  return *this;
}

bool ExactSum::operator==(const ExactSum& other) const {
  std::array<std::uint32_t, kDigits> mine{};
  std::array<std::uint32_t, kDigits> theirs{};
  const bool mine_number = normalised(mine);
  const bool theirs_number = other.normalised(theirs);
  if (!mine_number || !theirs_number) {
    return mine_number == theirs_number;
  }
  return mine == theirs;
}

double ExactSum::value() const {
  std::array<std::uint32_t, kDigits> digits{};
  if (!normalised(digits)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::size_t top = kDigits;
  while (top > 0 && digits[top - 1] == 0) {
    --top;
  }
  if (top == 0) {
    return 0.0;
  }
  --top;
  // Below 2⁵³, N · 2⁻¹⁰⁷⁴ is a double exactly, and its bit pattern is N: a subnormal's fraction
  // below 2⁵², the smallest exponent's significand (hidden bit included) from 2⁵² to 2⁵³.
  const std::uint64_t low = digits[0] | (std::uint64_t{digits[1]} << 32);
  if (top < 2 && low < kExactBelow) {
    return std::bit_cast<double>(low);
  }
  return round_to_double(digits, top);
}

std::array<std::uint32_t, ExactSum::kDigits> ExactSum::digits() const {
  std::array<std::uint32_t, kDigits> out{};
  if (!normalised(out)) {
    throw std::logic_error("ExactSum::digits: the sum is not a number");
  }
  return out;
}

ExactSum ExactSum::from_digits(std::span<const std::uint32_t> digits) {
  if (digits.size() != kDigits) {
    throw std::invalid_argument("ExactSum::from_digits: " + std::to_string(digits.size()) + " digits, expected " +
                                std::to_string(kDigits));
  }
  ExactSum sum;
  for (std::size_t i = 0; i < kDigits; ++i) {
    sum.chunks_[i] = digits[i];
  }
  return sum;
}

} // namespace hazsim
