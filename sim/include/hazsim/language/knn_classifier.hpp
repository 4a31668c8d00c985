#pragma once
//! \file knn_classifier.hpp
//! k-nearest-neighbour word classifier (Euclidean distance, majority vote), the Table II baselines
//! 1-NN, 3-NN, 5-NN and 11-NN.
//!
//! Tie rules. The training data repeats words (the same word, the same vector, rated by many
//! annotators), so exact distance ties are the rule, not the exception: the k nearest tuples of a
//! word seen in training are k of its own training tuples, and which k decides the vote.
//! Equidistant tuples are taken in a seeded random order (a Philox permutation of the training
//! rows, purpose knn_tie_break): the k neighbours are then a uniform random sample of the tied
//! tuples, and the answer does not depend on the order in which the dataset happens to store them
//! (taking the first-stored ones instead picks annotators of the same few images, and costs 2 to
//! 4 points of top-1 on the test set). Identical training vectors are grouped before distances are
//! computed, so "equidistant" is exact, not at the mercy of rounding. A tie of the vote goes to the
//! lowest level (what scikit-learn's mode-based vote does). Probabilities are the vote shares.

#include "hazsim/language/classifier.hpp"

namespace hazsim {

class NearestNeighbourClassifier final : public Classifier {
public:
  //! `tie_seed` seeds the order of equidistant training tuples.
  NearestNeighbourClassifier(int k, std::uint64_t tie_seed);

  std::string name() const override;
  std::string solver() const override { return "hazsim k-NN"; }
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
  std::uint64_t tie_seed_;
  bool fitted_ = false;
  FeatureMatrix distinct_;                 // distinct training vectors, in tie order of their first tuple
  std::vector<std::size_t> label_begin_;   // labels of distinct vector v: labels_[label_begin_[v] …)
  std::vector<std::int8_t> labels_;        // in tie order within each distinct vector
};

} // namespace hazsim
