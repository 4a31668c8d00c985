#pragma once
//! \file logistic_regression.hpp
//! L2-regularised logistic regression for the word classifier (Table II "LR"): liblinear's primal
//! trust-region Newton solver (L2R_LR, C = 1), one-vs-rest over the levels — liblinear
//! has no multinomial logistic regression. A bias feature of value 1 is appended (liblinear's -B 1,
//! so the intercept is regularised like the weights). Rows are presented in level order, so a tie
//! of the decision values goes to the lower level. Probabilities are liblinear's: the one-vs-rest
//! logistic outputs, normalised to sum to 1.

#include "hazsim/language/classifier.hpp"

#include <memory>

namespace hazsim {

struct LogisticRegressionParameters {
  double C = 1;
  //! liblinear's eps: scikit-learn's tol (liblinear's own default, 0.01, stops further from the optimum)
  double tolerance = 1e-4;
  double bias = 1;         //!< value of the appended bias feature
};

class LogisticRegressionClassifier final : public Classifier {
public:
  explicit LogisticRegressionClassifier(LogisticRegressionParameters parameters = {});
  ~LogisticRegressionClassifier() override;

  std::string name() const override { return "LR"; }
  std::string solver() const override { return "liblinear -s 0, one-vs-rest"; }
  std::string parameters_json() const override;
  void fit(const FeatureMatrix& features, std::span<const int> labels) override;
  std::vector<int> predict(const FeatureMatrix& features) const override;
  bool has_probabilities() const override { return model_ != nullptr; }
  std::vector<DangerPmf> predict_probabilities(const FeatureMatrix& features) const override;
  void save(const h5::Node& group) const override;

  //! Reads a model written by save.
  static std::unique_ptr<LogisticRegressionClassifier> load(const h5::Node& group);

private:
  struct Model;
  const Model& fitted() const;

  LogisticRegressionParameters parameters_;
  std::unique_ptr<Model> model_;
};

} // namespace hazsim
