#pragma once
//! \file knn_classifier.hpp
//! k-nearest-neighbour word classifier (Euclidean distance, majority vote), the Table II baselines
//! 1-NN, 3-NN, 5-NN and 11-NN.
//!
//! Tie rules. The training data repeats words (the same word, the same vector, rated by many
//! annotators), so exact distance ties are the rule, not the exception. Neighbours are ordered by
//! distance and, at equal distance, by their position in the training data: the k neighbours of
//! a word seen in training are its first k training tuples. Identical training vectors are grouped
//! before distances are computed, so "equal distance" is exact, not at the mercy of rounding. A
//! tie of the vote goes to the lowest level (what scikit-learn's mode-based vote does).
//! Probabilities are the neighbours' vote shares.

#include "hazsim/classifier.hpp"

namespace hazsim {

class NearestNeighbourClassifier final : public Classifier {
public:
  explicit NearestNeighbourClassifier(int k);

  std::string name() const override;
  std::string parameters_json() const override;
  void fit(const FeatureMatrix& features, std::span<const int> labels) override;
  std::vector<int> predict(const FeatureMatrix& features) const override;
  bool has_probabilities() const override { return fitted_; }
  std::vector<DangerPmf> predict_probabilities(const FeatureMatrix& features) const override;
  void save(const h5::Node& group) const override;

  //! Reads a model written by save.
  static std::unique_ptr<NearestNeighbourClassifier> load(const h5::Node& group);

  //! The vote counts of the k neighbours (index 0 is level 1) of each row.
  std::vector<std::array<int, kDangerLevels>> neighbour_votes(const FeatureMatrix& features) const;

private:
  int k_;
  bool fitted_ = false;
  FeatureMatrix distinct_;                 // distinct training vectors, in order of first appearance
  Eigen::VectorXd distinct_norms_;         // their squared norms
  std::vector<std::size_t> label_begin_;   // labels of distinct vector v: labels_[label_begin_[v] …)
  std::vector<std::int8_t> labels_;        // in training order within each distinct vector
};

} // namespace hazsim
