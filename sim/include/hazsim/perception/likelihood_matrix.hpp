#pragma once
//! \file likelihood_matrix.hpp
//! A sensing likelihood l(i | d) = p(y = i | D = d) over danger levels: row i is the estimate the
//! sensor (a CNN, a word classifier) reports, column d the true level. Each column sums to 1.

#include "hazsim/core/danger.hpp"

#include <array>
#include <cstddef>

namespace hazsim {

class LikelihoodMatrix {
public:
  //! Every estimate equally likely under every truth (a sensor that says nothing).
  static LikelihoodMatrix uniform();
  //! From rows[estimate − 1][truth − 1].
  static LikelihoodMatrix from_rows(const std::array<std::array<double, kDangerLevels>, kDangerLevels>& rows);

  //! l(estimate | truth) for levels 1..5.
  double operator()(int estimate, int truth) const { return values_[index(estimate, truth)]; }
  double& at(int estimate, int truth) { return values_[index(estimate, truth)]; }

  //! Row-major values, [estimate − 1][truth − 1] (the layout written to HDF5).
  const std::array<double, kDangerLevels * kDangerLevels>& row_major() const { return values_; }
  static LikelihoodMatrix from_row_major(const std::array<double, kDangerLevels * kDangerLevels>& values);

  //! True when every entry is finite and non-negative and every column sums to 1 within tolerance.
  bool is_column_stochastic(double tolerance = 1e-9) const;

private:
  static std::size_t index(int estimate, int truth) {
    return static_cast<std::size_t>((estimate - 1) * kDangerLevels + (truth - 1));
  }
  std::array<double, kDangerLevels * kDangerLevels> values_{};
};

//! Raw counts of a sensor's estimates against the truth, [estimate − 1][truth − 1].
using ConfusionCounts = std::array<std::array<std::size_t, kDangerLevels>, kDangerLevels>;

} // namespace hazsim
