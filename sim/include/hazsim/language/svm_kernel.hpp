#pragma once
//! \file svm_kernel.hpp
//! The kernels of the support vector machines (svm_classifier.hpp), evaluated by hazsim rather
//! than by libsvm but with libsvm's own formulas in libsvm's order of operations: sums in feature
//! order (pairwise_sums.hpp), (γ⟨x, x'⟩ + coef0)^degree by libsvm's repeated squaring, and the RBF
//! from ‖x‖² + ‖y‖² − 2⟨x, y⟩ where libsvm trains but from Σ (x − y)² where it predicts, since
//! libsvm computes it those two ways. A kernel table built here therefore holds the values libsvm
//! would have computed, bit for bit, and handing it to libsvm as a precomputed kernel leaves the
//! fitted model and its predictions unchanged.

#include "hazsim/language/classifier.hpp"

namespace hazsim {

//! ⟨x, x'⟩, (γ⟨x, x'⟩ + coef0)^degree or exp(−γ‖x − x'‖²).
enum class SvmKernel { linear, polynomial, rbf };

//! scikit-learn's name of the kernel ("linear", "poly", "rbf"): the spelling of the parameters
//! JSON and of saved models.
const char* svm_kernel_name(SvmKernel kernel);

//! scikit-learn's gamma = "scale": 1 / (columns · Var(all values)), or 1 when the variance is 0.
double scale_gamma(const FeatureMatrix& features);

//! A kernel with its resolved parameters, evaluated as libsvm evaluates it: sums in feature order,
//! (γ⟨x, y⟩ + coef0)^degree by libsvm's repeated squaring.
struct SvmKernelFunction {
  SvmKernel kernel = SvmKernel::rbf;
  double gamma = 1;
  int degree = 3;
  double coef0 = 0;

  //! K(vᵢ, vⱼ) for all rows of `vectors` as libsvm's training computes it (the RBF from
  //! ‖x‖² + ‖y‖² − 2⟨x, y⟩). Symmetric bit for bit.
  Eigen::MatrixXd gram(const FeatureMatrix& vectors) const;
  //! K(aᵢ, bⱼ) as libsvm's prediction computes it (the RBF from Σ (x − y)²).
  Eigen::MatrixXd matrix(const FeatureMatrix& a, const FeatureMatrix& b) const;
};

} // namespace hazsim
