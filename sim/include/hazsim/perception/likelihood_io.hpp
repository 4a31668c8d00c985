#pragma once
//! \file likelihood_io.hpp
//! Storing a cross-validated likelihood in a group of an HDF5 file:
//!   mean      float64 [5, 5]     l(i | d), rows = estimate i, columns = true level d
//!   per_fold  float64 [K, 5, 5]  one matrix per fold
//!   counts    uint64  [K, 5, 5]  the raw confusion counts behind them
//! with attributes `folds` (K) and `truth` (what "true level" meant, e.g. "mode").

#include "hazsim/perception/likelihood_matrix.hpp"
#include "hazsim/io/h5.hpp"

#include <string>
#include <vector>

namespace hazsim {

struct CrossValidatedLikelihood;

struct StoredLikelihood {
  LikelihoodMatrix mean;
  std::vector<LikelihoodMatrix> per_fold;
  std::vector<ConfusionCounts> counts;
  std::string truth;
};

StoredLikelihood stored_likelihood(const CrossValidatedLikelihood& likelihood, std::string truth);

void write_likelihood(const h5::Node& group, const StoredLikelihood& likelihood);
//! Reads and checks a likelihood group: shapes, and every column of `mean` and of the folds that
//! contain the level a PMF (finite, non-negative, summing to 1 within 1e-9).
StoredLikelihood read_likelihood(const h5::Node& group);

} // namespace hazsim
