#include "hazsim/language/knn_classifier.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/language/pairwise_sums.hpp"
#include "hazsim/core/parallel_tasks.hpp"
#include "hazsim/core/rng.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

namespace hazsim {
namespace {

std::string_view row_bytes(const FeatureMatrix& features, Eigen::Index row) {
  return {reinterpret_cast<const char*>(features.data() + row * features.cols()),
          static_cast<std::size_t>(features.cols()) * sizeof(double)};
}

// Queries per block of the distance computation: one GEMM of block × distinct vectors.
constexpr Eigen::Index kQueryBlock = 256;

} // namespace

NearestNeighbourClassifier::NearestNeighbourClassifier(int k, std::uint64_t tie_seed) : k_(k), tie_seed_(tie_seed) {
  if (k < 1) {
    throw std::invalid_argument("k-NN: k must be at least 1");
  }
}

std::string NearestNeighbourClassifier::name() const { return std::to_string(k_) + "-NN"; }

std::string NearestNeighbourClassifier::parameters_json() const {
  nlohmann::ordered_json json;
  json["k"] = k_;
  json["metric"] = "euclidean";
  json["weights"] = "uniform";
  json["distance_ties"] = "seeded random order of the training tuples";
  json["tie_seed"] = tie_seed_;
  json["vote_ties"] = "lowest level";
  return json.dump();
}

void NearestNeighbourClassifier::fit(const FeatureMatrix& features, std::span<const int> labels) {
  if (static_cast<std::size_t>(features.rows()) != labels.size() || features.rows() == 0) {
    throw std::invalid_argument("k-NN fit: features and labels differ in length, or are empty");
  }
  // Visit the rows in the tie order; group identical vectors (exact bytes) in order of first visit.
  RandomStream stream(tie_seed_, RandomPurpose::knn_tie_break);
  const std::vector<std::uint32_t> tie_order = sample_without_replacement(
      stream, static_cast<std::uint32_t>(features.rows()), static_cast<std::uint32_t>(features.rows()));
  std::unordered_map<std::string_view, std::size_t> distinct_of;
  std::vector<Eigen::Index> first_row;
  std::vector<std::vector<std::int8_t>> members;
  for (const std::uint32_t row : tie_order) {
    const auto r = static_cast<Eigen::Index>(row);
    if (!is_danger_level(labels[static_cast<std::size_t>(r)])) {
      throw std::invalid_argument("k-NN fit: label outside 1..5");
    }
    const auto [it, inserted] = distinct_of.emplace(row_bytes(features, r), first_row.size());
    if (inserted) {
      first_row.push_back(r);
      members.emplace_back();
    }
    members[it->second].push_back(static_cast<std::int8_t>(labels[static_cast<std::size_t>(r)]));
  }
  distinct_.resize(static_cast<Eigen::Index>(first_row.size()), features.cols());
  label_begin_.assign(1, 0);
  labels_.clear();
  for (std::size_t v = 0; v < first_row.size(); ++v) {
    distinct_.row(static_cast<Eigen::Index>(v)) = features.row(first_row[v]);
    labels_.insert(labels_.end(), members[v].begin(), members[v].end());
    label_begin_.push_back(labels_.size());
  }
  fitted_ = true;
}

std::vector<std::array<int, kDangerLevels>> NearestNeighbourClassifier::neighbour_votes(const FeatureMatrix& features) const {
  if (!fitted_) {
    throw std::logic_error(name() + ": not fitted");
  }
  if (features.cols() != distinct_.cols()) {
    throw std::invalid_argument(name() + ": features of the wrong dimension");
  }
  std::vector<std::array<int, kDangerLevels>> votes(static_cast<std::size_t>(features.rows()));
  const auto blocks = static_cast<std::size_t>((features.rows() + kQueryBlock - 1) / kQueryBlock);
  run_tasks(blocks, [&](std::size_t block) {
    const Eigen::Index begin = static_cast<Eigen::Index>(block) * kQueryBlock;
    const Eigen::Index rows = std::min(kQueryBlock, features.rows() - begin);
    const FeatureMatrix queries = features.middleRows(begin, rows);
    const Eigen::MatrixXd distance = pairwise_squared_distances(queries, distinct_); // exact sums, no cancellation
    std::vector<std::size_t> order(static_cast<std::size_t>(distinct_.rows()));
    for (Eigen::Index q = 0; q < rows; ++q) {
      std::iota(order.begin(), order.end(), std::size_t{0});
      // Enough distinct vectors to hold k tuples: at most k of them.
      const std::size_t candidates = std::min(order.size(), static_cast<std::size_t>(k_));
      auto closer = [&](std::size_t a, std::size_t b) {
        const double da = distance(q, static_cast<Eigen::Index>(a)), db = distance(q, static_cast<Eigen::Index>(b));
        return da < db || (da == db && a < b);
      };
      std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(candidates), order.end(), closer);
      std::array<int, kDangerLevels> counts{};
      int taken = 0;
      for (std::size_t c = 0; c < candidates && taken < k_; ++c) {
        for (std::size_t m = label_begin_[order[c]]; m < label_begin_[order[c] + 1] && taken < k_; ++m, ++taken) {
          ++counts[static_cast<std::size_t>(labels_[m] - 1)];
        }
      }
      votes[static_cast<std::size_t>(begin + q)] = counts;
    }
  });
  return votes;
}

std::vector<int> NearestNeighbourClassifier::predict(const FeatureMatrix& features) const {
  std::vector<int> levels;
  for (const auto& counts : neighbour_votes(features)) {
    // max_element returns the first maximum: a tied vote goes to the lowest level.
    levels.push_back(static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin()) + 1);
  }
  return levels;
}

std::vector<DangerPmf> NearestNeighbourClassifier::predict_probabilities(const FeatureMatrix& features) const {
  std::vector<DangerPmf> pmfs;
  for (const auto& counts : neighbour_votes(features)) {
    const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
    DangerPmf pmf{};
    for (std::size_t i = 0; i < pmf.size(); ++i) {
      pmf[i] = counts[i] / total;
    }
    pmfs.push_back(pmf);
  }
  return pmfs;
}

void NearestNeighbourClassifier::save(const h5::Node& group) const {
  if (!fitted_) {
    throw std::logic_error(name() + ": not fitted");
  }
  group.set_attribute("name", name());
  group.set_attribute("parameters", parameters_json());
  group.set_attribute("k", static_cast<std::int64_t>(k_));
  group.set_attribute("tie_seed", static_cast<std::int64_t>(tie_seed_));
  const std::vector<double> vectors(distinct_.data(), distinct_.data() + distinct_.size());
  group.write("distinct_vectors", vectors,
              {static_cast<hsize_t>(distinct_.rows()), static_cast<hsize_t>(distinct_.cols())});
  group.write<std::uint64_t>("label_begin", std::vector<std::uint64_t>(label_begin_.begin(), label_begin_.end()));
  group.write("labels", labels_);
}

std::unique_ptr<NearestNeighbourClassifier> NearestNeighbourClassifier::load(const h5::Node& group) {
  const std::int64_t k = group.int_attribute("k");
  if (k < 1 || k > 1000000) {
    group.fail("", "implausible k");
  }
  auto model = std::make_unique<NearestNeighbourClassifier>(
      static_cast<int>(k), static_cast<std::uint64_t>(group.int_attribute("tie_seed")));
  std::vector<hsize_t> shape;
  const auto vectors = group.read<double>("distinct_vectors", &shape);
  if (shape.size() != 2 || shape[0] == 0 || shape[1] == 0) {
    group.fail("distinct_vectors", "must be a non-empty [vectors, dimensions] matrix");
  }
  const auto begin = group.read_shaped<std::uint64_t>("label_begin", {shape[0] + 1});
  const auto labels = group.read<std::int8_t>("labels");
  if (begin.front() != 0 || begin.back() != labels.size() || !std::is_sorted(begin.begin(), begin.end()) ||
      std::adjacent_find(begin.begin(), begin.end()) != begin.end()) {
    group.fail("label_begin", "must rise strictly from 0 to the number of labels");
  }
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!is_danger_level(labels[i])) {
      group.fail("labels", "element " + std::to_string(i) + " is not a danger level");
    }
  }
  model->distinct_ = Eigen::Map<const FeatureMatrix>(vectors.data(), static_cast<Eigen::Index>(shape[0]),
                                                     static_cast<Eigen::Index>(shape[1]));
  model->label_begin_.assign(begin.begin(), begin.end());
  model->labels_ = labels;
  model->fitted_ = true;
  return model;
}

} // namespace hazsim
