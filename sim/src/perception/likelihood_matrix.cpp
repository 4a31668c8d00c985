#include "hazsim/perception/likelihood_matrix.hpp"

#include <cmath>

namespace hazsim {

LikelihoodMatrix LikelihoodMatrix::uniform() {
  LikelihoodMatrix matrix;
  matrix.values_.fill(1.0 / kDangerLevels);
  return matrix;
}

LikelihoodMatrix LikelihoodMatrix::from_rows(const std::array<std::array<double, kDangerLevels>, kDangerLevels>& rows) {
  LikelihoodMatrix matrix;
  for (int i = 1; i <= kDangerLevels; ++i) {
    for (int d = 1; d <= kDangerLevels; ++d) {
      matrix.at(i, d) = rows[static_cast<std::size_t>(i - 1)][static_cast<std::size_t>(d - 1)];
    }
  }
  return matrix;
}

LikelihoodMatrix LikelihoodMatrix::from_row_major(const std::array<double, kDangerLevels * kDangerLevels>& values) {
  LikelihoodMatrix matrix;
  matrix.values_ = values;
  return matrix;
}

bool LikelihoodMatrix::is_column_stochastic(double tolerance) const {
  for (int d = 1; d <= kDangerLevels; ++d) {
    double sum = 0;
    for (int i = 1; i <= kDangerLevels; ++i) {
      const double value = (*this)(i, d);
      if (!std::isfinite(value) || value < 0) {
        return false;
      }
      sum += value;
    }
    if (std::abs(sum - 1.0) > tolerance) {
      return false;
    }
  }
  return true;
}

} // namespace hazsim
