#include "hazsim/perception/likelihood_io.hpp"

#include "hazsim/perception/cross_validation.hpp"

#include <cmath>

namespace hazsim {
namespace {
constexpr auto kCells = static_cast<std::size_t>(kDangerLevels * kDangerLevels);
constexpr auto kLevels = static_cast<hsize_t>(kDangerLevels);

// One fold's l(i|d): each column a PMF, or all zero when the fold held no item of level d.
bool is_fold_likelihood(const LikelihoodMatrix& matrix) {
  for (int d = 1; d <= kDangerLevels; ++d) {
    double sum = 0;
    for (int i = 1; i <= kDangerLevels; ++i) {
      const double value = matrix(i, d);
      if (!std::isfinite(value) || value < 0) {
        return false;
      }
      sum += value;
    }
    if (sum != 0 && std::abs(sum - 1.0) > 1e-9) {
      return false;
    }
  }
  return true;
}
} // namespace

StoredLikelihood stored_likelihood(const CrossValidatedLikelihood& likelihood, std::string truth) {
  return StoredLikelihood{likelihood.mean, likelihood.per_fold, likelihood.counts, std::move(truth)};
}

void write_likelihood(const h5::Node& group, const StoredLikelihood& likelihood) {
  const auto& mean = likelihood.mean.row_major();
  group.write<double>("mean", std::vector<double>(mean.begin(), mean.end()), {kLevels, kLevels});
  std::vector<double> per_fold;
  std::vector<std::uint64_t> counts;
  for (std::size_t f = 0; f < likelihood.per_fold.size(); ++f) {
    const auto& values = likelihood.per_fold[f].row_major();
    per_fold.insert(per_fold.end(), values.begin(), values.end());
    for (const auto& row : likelihood.counts[f]) {
      counts.insert(counts.end(), row.begin(), row.end());
    }
  }
  const auto folds = static_cast<hsize_t>(likelihood.per_fold.size());
  group.write("per_fold", per_fold, {folds, kLevels, kLevels});
  group.write("counts", counts, {folds, kLevels, kLevels});
  group.set_attribute("folds", static_cast<std::int64_t>(folds));
  group.set_attribute("truth", likelihood.truth);
}

StoredLikelihood read_likelihood(const h5::Node& group) {
  StoredLikelihood likelihood;
  const std::int64_t folds = group.int_attribute("folds");
  if (folds < 0 || folds > 10000) {
    group.fail("", "implausible 'folds' attribute");
  }
  const auto k = static_cast<hsize_t>(folds);
  const auto mean = group.read_shaped<double>("mean", {kLevels, kLevels});
  const auto per_fold = group.read_shaped<double>("per_fold", {k, kLevels, kLevels});
  const auto counts = group.read_shaped<std::uint64_t>("counts", {k, kLevels, kLevels});
  auto matrix_at = [&](const std::vector<double>& values, std::size_t offset) {
    std::array<double, kCells> cells{};
    std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(offset), kCells, cells.begin());
    return LikelihoodMatrix::from_row_major(cells);
  };
  likelihood.mean = matrix_at(mean, 0);
  if (!likelihood.mean.is_column_stochastic(1e-9)) {
    group.fail("mean", "is not a likelihood: a column is not a PMF (finite, ≥ 0, sum 1 within 1e-9)");
  }
  for (std::size_t f = 0; f < k; ++f) {
    likelihood.per_fold.push_back(matrix_at(per_fold, f * kCells));
    if (!is_fold_likelihood(likelihood.per_fold.back())) {
      group.fail("per_fold", "fold " + std::to_string(f) +
                                 ": a column is neither a PMF (finite, ≥ 0, sum 1 within 1e-9) nor all zero");
    }
    ConfusionCounts fold_counts{};
    for (std::size_t cell = 0; cell < kCells; ++cell) {
      fold_counts[cell / kDangerLevels][cell % kDangerLevels] = counts[f * kCells + cell];
    }
    likelihood.counts.push_back(fold_counts);
  }
  likelihood.truth = group.string_attribute("truth");
  return likelihood;
}

} // namespace hazsim
