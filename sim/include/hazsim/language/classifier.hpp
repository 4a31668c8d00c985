#pragma once
//! \file classifier.hpp
//! The word classifiers of language perception (paper Section VI, Table II) behind one small
//! interface: fit on a feature matrix with danger labels 1..5, predict a level, and predict class
//! probabilities where the model has them. A registry makes each model by its Table II key.

#include "hazsim/core/enum_text.hpp"
#include "hazsim/core/danger.hpp"
#include "hazsim/io/h5.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! One feature vector per row (row-major, as libsvm and liblinear read them).
using FeatureMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Classifier {
public:
  virtual ~Classifier() = default;

  //! The model's key, e.g. "SVM-rbf".
  virtual std::string name() const = 0;
  //! The library and method that fit it, for the tables, e.g. "libsvm C-SVC, one-vs-one".
  virtual std::string solver() const = 0;
  //! The parameters that determine the fitted model, as one JSON object (also set after fit, e.g.
  //! the resolved gamma).
  virtual std::string parameters_json() const = 0;

  //! Fits the model; `labels` holds one level 1..5 per row of `features`. Refits from scratch.
  virtual void fit(const FeatureMatrix& features, std::span<const int> labels) = 0;
  //! One level per row. Requires a fitted model.
  virtual std::vector<int> predict(const FeatureMatrix& features) const = 0;

  //! True when predict_probabilities is available (after fit, for models configured for it).
  virtual bool has_probabilities() const { return false; }
  //! Class probabilities per row (index 0 is level 1); std::logic_error without them.
  virtual std::vector<DangerPmf> predict_probabilities(const FeatureMatrix& features) const;

  //! Writes the fitted model into `group` (attribute `name` plus the model's own datasets).
  virtual void save(const h5::Node& group) const = 0;
};

//! The library that solves SVM-linear (the other models have one each).
enum class LinearSvmSolver {
  libsvm,   //!< libsvm's C-SVC with the linear kernel (has probabilities: the language cache's)
  liblinear //!< liblinear's -s 3 one-vs-one (no probabilities; Table II's default, ~10× faster)
};

//! "libsvm" or "liblinear".
inline const EnumText<LinearSvmSolver> kLinearSvmSolverWords{{LinearSvmSolver::libsvm, "libsvm"},
                                                             {LinearSvmSolver::liblinear, "liblinear"}};
inline std::string_view linear_svm_solver_name(LinearSvmSolver solver) { return kLinearSvmSolverWords.name(solver); }
//! The solver of that name; UsageError naming the known ones otherwise.
LinearSvmSolver parse_linear_svm_solver(std::string_view name);

//! What a classifier is asked for beyond its Table II definition.
struct ClassifierSettings {
  //! Fit what predict_probabilities needs (libsvm: Platt scaling by an internal 5-fold CV, ~5× the
  //! fitting time). The table and the cross-validated likelihood need only levels.
  bool probabilities = false;
  //! Seed of a model's randomness: the order of a k-NN's equidistant tuples, libsvm's probability
  //! calibration (which draws its folds with C rand()).
  std::uint64_t seed = 1;
  //! libsvm's kernel cache per binary problem, in MB (a time/memory trade-off; no effect on results).
  double svm_cache_mb = 1000;
  //! Who solves SVM-linear. libsvm by default, since the language cache needs probabilities;
  //! Table II asks for liblinear (language_table.hpp). liblinear with probabilities is a UsageError.
  LinearSvmSolver linear_svm_solver = LinearSvmSolver::libsvm;
};

//! The Table II models in table order: 1-NN, 3-NN, 5-NN, 11-NN, LR, SVM-linear, SVM-poly, SVM-rbf.
const std::vector<std::string>& table_model_names();

//! A new, unfitted classifier; UsageError for a name not in table_model_names().
std::unique_ptr<Classifier> make_classifier(std::string_view name, const ClassifierSettings& settings = {});

//! A fitted classifier read back from a group written by Classifier::save.
std::unique_ptr<Classifier> load_classifier(const h5::Node& group);

} // namespace hazsim
