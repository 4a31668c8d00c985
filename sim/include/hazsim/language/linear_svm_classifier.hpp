#pragma once
//! \file linear_svm_classifier.hpp
//! The linear SVM of Table II solved by liblinear instead of libsvm: liblinear's L2-regularised
//! L1-loss SVC in the dual (`-s 3`, the hinge loss of libsvm's C-SVC), one binary problem per pair
//! of danger levels and libsvm's one-vs-one vote over them (one_vs_one_vote.hpp), so the model is
//! the formulation of the libsvm row with the same C, features and training tuples. It differs
//! from libsvm's in two documented ways: the intercept is liblinear's bias feature (`-B 1`, so it
//! is regularised like the weights) and the solver is coordinate descent stopped at liblinear's
//! tolerance rather than SMO at libsvm's. On the real data the row agrees with libsvm's within
//! a few tenths of a point (docs/data-formats.md records the measurement) at a fraction of the
//! time, since liblinear never forms a kernel.
//!
//! liblinear's dual solver visits the variables in an order drawn with C rand(), whose state is
//! process-wide, so each binary problem is solved after srand(seed) under the lock every
//! rand()-drawing fit holds (c_rand_lock.hpp): the model depends on the seed only, never on the
//! threads. The binary problems therefore run one after the other (10 for 5 levels). There are no
//! class probabilities (liblinear has none for hinge-loss SVMs): the language cache, which stores
//! them, keeps libsvm's SVM-linear.

#include "hazsim/language/classifier.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace hazsim {

struct LinearSvmParameters {
  double C = 1;             //!< as the libsvm row
  double tolerance = 0.1;   //!< liblinear's eps (its own default for -s 3)
  double bias = 1;          //!< value of the appended bias feature (liblinear's -B)
};

class LinearSvmClassifier final : public Classifier {
public:
  LinearSvmClassifier(std::string name, LinearSvmParameters parameters, std::uint64_t seed);
  ~LinearSvmClassifier() override;

  std::string name() const override { return name_; }
  std::string solver() const override { return "liblinear -s 3, one-vs-one"; }
  std::string parameters_json() const override;
  void fit(const FeatureMatrix& features, std::span<const int> labels) override;
  std::vector<int> predict(const FeatureMatrix& features) const override;
  void save(const h5::Node& group) const override;

  //! Reads a model written by save.
  static std::unique_ptr<LinearSvmClassifier> load(const h5::Node& group);

  //! The levels present in the training data, ascending.
  const std::vector<int>& classes() const;
  //! The decision values of the k(k − 1)/2 one-vs-one classifiers for one feature vector, in
  //! libsvm's order (positive: the lower level of the pair).
  std::vector<double> decision_values(std::span<const double> features) const;

private:
  struct Model;
  const Model& fitted() const;

  std::string name_;
  LinearSvmParameters parameters_;
  std::uint64_t seed_;
  std::unique_ptr<Model> model_;
};

} // namespace hazsim
