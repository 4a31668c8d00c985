#pragma once
//! \file exact_sum.hpp
//! An exact sum of non-negative doubles whose result does not depend on the order or the grouping
//! of its additions.
//!
//! A sweep totals every cell's mission times and path lengths over many runs. As running double
//! sums those totals are rounded after every addition, so the bits of the result depend on the
//! order the runs were added in: whoever totals them must follow the run order, and blocks totalled
//! on different MPI ranks could not be merged in arrival order without changing the result.
//! `ExactSum` keeps the sum exactly, as an integer, and rounds only once, when it is reported:
//! partial sums of blocks may be merged in any order and grouping and give the same bits.
//!
//! The exact value is the integer N = Σ xᵢ · 2¹⁰⁷⁴ (2⁻¹⁰⁷⁴ being the smallest subnormal, every
//! double is an integer multiple of it), held as `kDigits` fixed-point digits of 32 bits. Each
//! digit lives in a 64-bit chunk whose upper half collects carries, so an addition adds to at most
//! three chunks and never propagates a carry; the carries are propagated once every
//! `kAddsBetweenCarries` additions (and on a copy whenever the value is read).

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace hazsim {

class ExactSum {
public:
  //! Digits of 32 bits: the largest double is below 2²⁰⁹⁸ · 2⁻¹⁰⁷⁴, so N of 2⁶⁴ of them is below
  //! 2²¹⁶², and ⌈2162 / 32⌉ = 68. (68 digits hold 2²¹⁷⁶: about 2⁷⁸ additions of DBL_MAX.)
  static constexpr std::size_t kDigits = 68;
  //! Additions (and merges) between two propagations of the carries. Each one adds less than 2³²
  //! to a chunk, so a chunk holds less than (pending + 1) · 2³² and stays far from 2⁶⁴, even when
  //! two sums with nearly this many pending additions are merged. Propagating costs ~70
  //! operations, under 10⁻⁴ of an addition once spread over this many.
  static constexpr std::uint32_t kAddsBetweenCarries = std::uint32_t{1} << 20;

  //! Adds x exactly. x must be finite and non-negative (−0.0 counts as zero): a NaN, an infinity
  //! or a negative value neither throws nor is added, it makes the sum "not a number" for good
  //! (`is_number()` false, `value()` NaN). Callers check that the reported value is finite, as
  //! the results' finite-number guard does, rather than every addition.
  void add(double x);

  //! Merges another sum: the result is the exact sum of both sets of additions. A sum that is not
  //! a number makes the result not a number. `s += s` doubles s.
  ExactSum& operator+=(const ExactSum& other);

  //! Whether the exact values are equal, whatever the order, grouping or pending carries that led
  //! to them. Sums that are not numbers equal each other and nothing else: this compares states,
  //! so == stays an equivalence relation (s == s for every s), unlike IEEE NaN.
  bool operator==(const ExactSum& other) const;

  //! The exact sum rounded once to the nearest double, ties to even: subnormal when small,
  //! +infinity from DBL_MAX + ½ ulp(DBL_MAX) on (IEEE round-to-nearest overflow), quiet NaN when
  //! the sum is not a number. O(kDigits), allocates nothing.
  double value() const;

  //! False after a NaN, an infinity or a negative value was added (or merged in), and in the
  //! practically unreachable case of a sum past the capacity of kDigits digits (which shows only
  //! once the carries are propagated, so this propagates them on a copy: O(kDigits)).
  bool is_number() const;

  //! The normalised digits of N, least significant first, for files and messages (each below 2³²).
  //! Throws std::logic_error when the sum is not a number: it has no digits.
  std::array<std::uint32_t, kDigits> digits() const;

  //! The sum whose normalised digits are `digits` (as written by digits()): the round trip is
  //! exact. Throws std::invalid_argument unless there are exactly kDigits of them.
  static ExactSum from_digits(std::span<const std::uint32_t> digits);

private:
  //! The cold path of add(): a value that is not finite and non-negative (or −0.0).
  void reject(std::uint64_t bits);
  //! Propagates the pending carries in place, so that each chunk holds one digit.
  void propagate_carries();
  //! N's normalised digits, computed on a copy; false when the sum is not a number.
  bool normalised(std::array<std::uint32_t, kDigits>& out) const;

  std::array<std::uint64_t, kDigits> chunks_{}; //!< chunk i: digit i of N plus carries (weight 2³²ⁱ)
  std::uint32_t pending_ = 0;                  //!< additions since the carries were propagated
  bool number_ = true;
};

inline void ExactSum::add(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  // The sign bit makes any negative value compare above +infinity's pattern, and NaNs lie above it
  // too: one comparison rejects every value that is not finite and non-negative.
  constexpr std::uint64_t kInfinityBits = 0x7FF0'0000'0000'0000;
  if (bits >= kInfinityBits) [[unlikely]] {
    reject(bits);
    return;
  }
  // x = significand · 2^(e − 1075) for a biased exponent e ≥ 1 (hidden bit set) and
  // x = fraction · 2⁻¹⁰⁷⁴ for a subnormal (e = 0), so x · 2¹⁰⁷⁴ = significand · 2^shift with
  // shift = max(e − 1, 0) ≤ 2045.
  const auto exponent = static_cast<std::uint32_t>(bits >> 52);
  const std::uint32_t normal = exponent != 0 ? 1 : 0;
  const std::uint64_t significand = (bits & 0x000F'FFFF'FFFF'FFFF) | (std::uint64_t{normal} << 52);
  const std::uint32_t shift = exponent - normal;
  // The significand shifted by shift mod 32 has at most 53 + 31 = 84 bits: three 32-bit pieces,
  // added to the chunks of digits shift / 32 (≤ 63) and the two above it.
  __extension__ typedef unsigned __int128 uint128; // GCC and Clang on 64-bit targets
  const uint128 shifted = static_cast<uint128>(significand) << (shift % 32);
  std::uint64_t* const chunk = chunks_.data() + shift / 32;
  chunk[0] += static_cast<std::uint32_t>(shifted);
  chunk[1] += static_cast<std::uint32_t>(shifted >> 32);
  chunk[2] += static_cast<std::uint64_t>(shifted >> 64);
  if (++pending_ == kAddsBetweenCarries) [[unlikely]] {
    propagate_carries();
  }
}

} // namespace hazsim
