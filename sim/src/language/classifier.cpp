#include "hazsim/language/classifier.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/language/knn_classifier.hpp"
#include "hazsim/language/linear_svm_classifier.hpp"
#include "hazsim/language/logistic_regression.hpp"
#include "hazsim/language/svm_classifier.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

namespace hazsim {

std::vector<DangerPmf> Classifier::predict_probabilities(const FeatureMatrix&) const {
  throw std::logic_error(name() + " has no class probabilities");
}

const std::vector<std::string>& table_model_names() {
  static const std::vector<std::string> names{"1-NN", "3-NN", "5-NN", "11-NN", "LR", "SVM-linear", "SVM-poly", "SVM-rbf"};
  return names;
}

LinearSvmSolver parse_linear_svm_solver(std::string_view name) {
  if (const std::optional<LinearSvmSolver> solver = kLinearSvmSolverWords.parse(name)) {
    return *solver;
  }
  throw UsageError("unknown linear SVM solver '" + std::string(name) + "' (known: libsvm, liblinear)");
}

namespace {
std::string known_models() { return fmt::format("{}", fmt::join(table_model_names(), ", ")); }

std::unique_ptr<Classifier> make_svm(std::string_view name, SvmKernel kernel, const ClassifierSettings& settings) {
  SvmParameters parameters;
  parameters.kernel = kernel;
  return std::make_unique<SvmClassifier>(std::string(name), parameters, settings);
}
} // namespace

std::unique_ptr<Classifier> make_classifier(std::string_view name, const ClassifierSettings& settings) {
  if (name == "1-NN" || name == "3-NN" || name == "5-NN" || name == "11-NN") {
    return std::make_unique<NearestNeighbourClassifier>(std::stoi(std::string(name)), settings.seed);
  }
  if (name == "LR") {
    return std::make_unique<LogisticRegressionClassifier>();
  }
  if (name == "SVM-linear") {
    if (settings.linear_svm_solver == LinearSvmSolver::liblinear) {
      if (settings.probabilities) {
        throw UsageError("SVM-linear by liblinear has no class probabilities (use the libsvm solver)");
      }
      return std::make_unique<LinearSvmClassifier>(std::string(name), LinearSvmParameters{}, settings.seed);
    }
    return make_svm(name, SvmKernel::linear, settings);
  }
  if (name == "SVM-poly") {
    return make_svm(name, SvmKernel::polynomial, settings);
  }
  if (name == "SVM-rbf") {
    return make_svm(name, SvmKernel::rbf, settings);
  }
  throw UsageError("unknown model '" + std::string(name) + "' (known: " + known_models() + ")");
}

std::unique_ptr<Classifier> load_classifier(const h5::Node& group) {
  const std::string name = group.string_attribute("name");
  if (name.ends_with("-NN")) {
    return NearestNeighbourClassifier::load(group);
  }
  if (name == "LR") {
    return LogisticRegressionClassifier::load(group);
  }
  if (name == "SVM-linear" && group.has_attribute("solver") && group.string_attribute("solver") == "liblinear") {
    return LinearSvmClassifier::load(group);
  }
  if (name.starts_with("SVM-")) {
    return SvmClassifier::load(group);
  }
  group.fail("", "unknown model '" + name + "'");
}

} // namespace hazsim
