#pragma once
//! \file gauss_hermite.hpp
//! Gauss–Hermite quadrature for expectations over a standard normal variable:
//! E[f(X)] ≈ Σᵢ wᵢ f(xᵢ), X ~ N(0, 1), exact for polynomials of degree < 2n.

#include <vector>

namespace hazsim {

struct GaussHermiteRule {
  std::vector<double> nodes;   //!< xᵢ, ascending
  std::vector<double> weights; //!< wᵢ > 0, summing to 1

  //! The n-point rule (n ≥ 1), computed by the Golub–Welsch method: the nodes are the
  //! eigenvalues of the Jacobi matrix of the probabilists' Hermite polynomials (Eigen's symmetric
  //! eigensolver), the weights the squared first components of its eigenvectors.
  static GaussHermiteRule with_points(int n);
};

} // namespace hazsim
