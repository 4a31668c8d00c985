#include "hazsim/core/gauss_hermite.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace hazsim {

GaussHermiteRule GaussHermiteRule::with_points(int n) {
  if (n < 1) {
    throw std::invalid_argument("GaussHermiteRule: at least one point");
  }
  // He_{k+1}(x) = x He_k(x) − k He_{k−1}(x): the Jacobi matrix has zero diagonal and √k beside it.
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) {
    jacobi(k - 1, k) = jacobi(k, k - 1) = std::sqrt(static_cast<double>(k));
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi);
  GaussHermiteRule rule;
  for (int i = 0; i < n; ++i) {
    rule.nodes.push_back(solver.eigenvalues()(i));
    const double first = solver.eigenvectors()(0, i);
    rule.weights.push_back(first * first); // times ∫φ = 1
  }
  return rule;
}

} // namespace hazsim
