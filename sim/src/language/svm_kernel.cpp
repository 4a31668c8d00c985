#include "hazsim/language/svm_kernel.hpp"

#include "hazsim/language/pairwise_sums.hpp"

#include <cmath>

namespace hazsim {
namespace {

// base^times by repeated squaring, as libsvm's powi.
double libsvm_powi(double base, int times) {
  double tmp = base, result = 1.0;
  for (int t = times; t > 0; t /= 2) {
    if (t % 2 == 1) {
      result *= tmp;
    }
    tmp = tmp * tmp;
  }
  return result;
}

} // namespace

const char* svm_kernel_name(SvmKernel kernel) {
  switch (kernel) {
  case SvmKernel::linear: return "linear";
  case SvmKernel::polynomial: return "poly";
  case SvmKernel::rbf: return "rbf";
  }
  return "?";
}

double scale_gamma(const FeatureMatrix& features) {
  const auto n = static_cast<double>(features.size());
  if (n == 0) {
    return 1.0;
  }
  double sum = 0; // two passes in a fixed order: the same γ for the same data, bit for bit
  for (Eigen::Index i = 0; i < features.size(); ++i) {
    sum += features.data()[i];
  }
  const double mean = sum / n;
  double squares = 0;
  for (Eigen::Index i = 0; i < features.size(); ++i) {
    const double deviation = features.data()[i] - mean;
    squares += deviation * deviation;
  }
  const double variance = squares / n;
  return variance > 0 ? 1.0 / (static_cast<double>(features.cols()) * variance) : 1.0;
}

Eigen::MatrixXd SvmKernelFunction::gram(const FeatureMatrix& vectors) const {
  Eigen::MatrixXd values = gram_dot_products(vectors);
  switch (kernel) {
  case SvmKernel::linear: break;
  case SvmKernel::polynomial:
    values = values.unaryExpr([this](double product) { return libsvm_powi(gamma * product + coef0, degree); });
    break;
  case SvmKernel::rbf: {
    const Eigen::VectorXd squares = values.diagonal(); // ⟨v, v⟩, as libsvm's x_square
    for (Eigen::Index j = 0; j < values.cols(); ++j) {
      for (Eigen::Index i = 0; i < values.rows(); ++i) {
        values(i, j) = std::exp(-gamma * (squares(i) + squares(j) - 2 * values(i, j)));
      }
    }
    break;
  }
  }
  return values;
}

Eigen::MatrixXd SvmKernelFunction::matrix(const FeatureMatrix& a, const FeatureMatrix& b) const {
  switch (kernel) {
  case SvmKernel::linear: return pairwise_dot_products(a, b);
  case SvmKernel::polynomial:
    return pairwise_dot_products(a, b).unaryExpr(
        [this](double product) { return libsvm_powi(gamma * product + coef0, degree); });
  case SvmKernel::rbf:
    return pairwise_squared_distances(a, b).unaryExpr([this](double distance) { return std::exp(-gamma * distance); });
  }
  return {};
}

} // namespace hazsim
