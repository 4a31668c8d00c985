#include "hazsim/language/pairwise_sums.hpp"

#include "hazsim/core/parallel_tasks.hpp"

#include <algorithm>
#include <stdexcept>

namespace hazsim {
namespace {

template <bool kDistance> void sums4(const double* x, const double* const y[4], Eigen::Index n, double out[4]) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    if constexpr (kDistance) {
      const double d0 = x[k] - y[0][k], d1 = x[k] - y[1][k], d2 = x[k] - y[2][k], d3 = x[k] - y[3][k];
      s0 += d0 * d0;
      s1 += d1 * d1;
      s2 += d2 * d2;
      s3 += d3 * d3;
    } else {
      s0 += x[k] * y[0][k];
      s1 += x[k] * y[1][k];
      s2 += x[k] * y[2][k];
      s3 += x[k] * y[3][k];
    }
  }
  out[0] = s0;
  out[1] = s1;
  out[2] = s2;
  out[3] = s3;
}

// out(i, j) = sum(aᵢ, bⱼ) for every i and j ≥ first_column(i), rows in parallel blocks.
template <bool kDistance, class FirstColumn>
Eigen::MatrixXd pairwise(const FeatureMatrix& a, const FeatureMatrix& b, FirstColumn first_column) {
  if (a.cols() != b.cols()) {
    throw std::invalid_argument("pairwise sums: matrices of different widths");
  }
  constexpr Eigen::Index kBlock = 8;
  const Eigen::Index d = a.cols();
  Eigen::MatrixXd out(a.rows(), b.rows());
  const auto blocks = static_cast<std::size_t>((a.rows() + kBlock - 1) / kBlock);
  run_tasks(blocks, [&](std::size_t block) {
    const Eigen::Index begin = static_cast<Eigen::Index>(block) * kBlock;
    for (Eigen::Index i = begin; i < std::min(a.rows(), begin + kBlock); ++i) {
      const double* x = a.data() + i * d;
      for (Eigen::Index j = first_column(i); j < b.rows(); j += 4) {
        const double* y[4];
        for (Eigen::Index q = 0; q < 4; ++q) {
          y[q] = b.data() + std::min(j + q, b.rows() - 1) * d; // past the end: the last row again
        }
        double sums[4];
        sums4<kDistance>(x, y, d, sums);
        for (Eigen::Index q = 0; q < 4 && j + q < b.rows(); ++q) {
          out(i, j + q) = sums[q];
        }
      }
    }
  });
  return out;
}

} // namespace

Eigen::MatrixXd pairwise_dot_products(const FeatureMatrix& a, const FeatureMatrix& b) {
  return pairwise<false>(a, b, [](Eigen::Index) { return Eigen::Index{0}; });
}

Eigen::MatrixXd gram_dot_products(const FeatureMatrix& vectors) {
  Eigen::MatrixXd out = pairwise<false>(vectors, vectors, [](Eigen::Index i) { return i; });
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      out(i, j) = out(j, i); // the same products in the same order
    }
  }
  return out;
}

Eigen::MatrixXd pairwise_squared_distances(const FeatureMatrix& a, const FeatureMatrix& b) {
  return pairwise<true>(a, b, [](Eigen::Index) { return Eigen::Index{0}; });
}

} // namespace hazsim
