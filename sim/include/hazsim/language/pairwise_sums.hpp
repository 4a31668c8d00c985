#pragma once
//! \file pairwise_sums.hpp
//! Dot products and squared Euclidean distances between the rows of two feature matrices, each
//! summed in feature order — the order libsvm's kernels sum in, so kernels built from them have
//! libsvm's bits — and independent of how the work is split between threads. Four sums run side
//! by side, which keeps the processor busy where one sum would wait on each addition.

#include "hazsim/language/classifier.hpp"

namespace hazsim {

//! ⟨aᵢ, bⱼ⟩ for every row i of `a` and j of `b`.
Eigen::MatrixXd pairwise_dot_products(const FeatureMatrix& a, const FeatureMatrix& b);
//! ⟨vᵢ, vⱼ⟩ for all rows of `vectors`: half the work, and symmetric bit for bit.
Eigen::MatrixXd gram_dot_products(const FeatureMatrix& vectors);
//! Σₖ (aᵢₖ − bⱼₖ)² for every row i of `a` and j of `b`.
Eigen::MatrixXd pairwise_squared_distances(const FeatureMatrix& a, const FeatureMatrix& b);

} // namespace hazsim
