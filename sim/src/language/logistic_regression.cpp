#include "hazsim/language/logistic_regression.hpp"

#include "hazsim/core/parallel_tasks.hpp"

#include "liblinear_input.hpp"

#include <linear.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <stdexcept>

namespace hazsim {
// A liblinear model whose memory hazsim owns; `view` is what liblinear's predict functions read.
struct LogisticRegressionClassifier::Model {
  int dimensions = 0;
  std::vector<int> label;
  std::vector<double> w; // (dimensions + 1) × weight vectors, liblinear's layout
  model view{};

  int weight_vectors() const { return label.size() == 2 ? 1 : static_cast<int>(label.size()); }

  void bind(double C, double tolerance, double bias) {
    view = model{};
    view.param.solver_type = L2R_LR;
    view.param.C = C;
    view.param.eps = tolerance;
    view.nr_class = static_cast<int>(label.size());
    view.nr_feature = dimensions;
    view.w = w.data();
    view.label = label.data();
    view.bias = bias;
  }
};

LogisticRegressionClassifier::LogisticRegressionClassifier(LogisticRegressionParameters parameters)
    : parameters_(parameters) {
  silence_liblinear();
}

LogisticRegressionClassifier::~LogisticRegressionClassifier() = default;

const LogisticRegressionClassifier::Model& LogisticRegressionClassifier::fitted() const {
  if (!model_) {
    throw std::logic_error("LR: not fitted");
  }
  return *model_;
}

std::string LogisticRegressionClassifier::parameters_json() const {
  nlohmann::ordered_json json;
  json["library"] = "liblinear " + std::to_string(LIBLINEAR_VERSION);
  json["solver"] = "L2R_LR (primal trust-region Newton)";
  json["multiclass"] = "one-vs-rest";
  json["penalty"] = "l2";
  json["C"] = parameters_.C;
  json["tolerance"] = parameters_.tolerance;
  json["bias"] = parameters_.bias;
  return json.dump();
}

void LogisticRegressionClassifier::fit(const FeatureMatrix& features, std::span<const int> labels) {
  if (static_cast<std::size_t>(features.rows()) != labels.size() || features.rows() == 0) {
    throw std::invalid_argument("LR fit: features and labels differ in length, or are empty");
  }
  std::vector<std::size_t> order(labels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return labels[a] < labels[b]; });
  std::vector<feature_node> nodes;
  std::vector<std::size_t> begin;
  std::vector<double> y;
  for (std::size_t r : order) {
    if (labels[r] < 1 || labels[r] > kDangerLevels) {
      throw std::invalid_argument("LR fit: label outside 1..5");
    }
    begin.push_back(nodes.size());
    append_liblinear_nodes(nodes, features.data() + static_cast<Eigen::Index>(r) * features.cols(), features.cols(),
                 parameters_.bias);
    y.push_back(labels[r]);
  }
  std::vector<feature_node*> x;
  for (std::size_t b : begin) {
    x.push_back(nodes.data() + b);
  }
  problem prob{};
  prob.l = static_cast<int>(y.size());
  prob.n = static_cast<int>(features.cols() + 1);
  prob.y = y.data();
  prob.x = x.data();
  prob.bias = parameters_.bias;
  parameter param{};
  param.solver_type = L2R_LR;
  param.eps = parameters_.tolerance;
  param.C = parameters_.C;
  model* trained = train(&prob, &param);
  auto fitted_model = std::make_unique<Model>();
  fitted_model->dimensions = static_cast<int>(features.cols());
  fitted_model->label.assign(trained->label, trained->label + trained->nr_class);
  const auto weights = static_cast<std::size_t>(fitted_model->weight_vectors()) *
                       static_cast<std::size_t>(features.cols() + 1);
  fitted_model->w.assign(trained->w, trained->w + weights);
  free_and_destroy_model(&trained);
  fitted_model->bind(parameters_.C, parameters_.tolerance, parameters_.bias);
  model_ = std::move(fitted_model);
}

std::vector<int> LogisticRegressionClassifier::predict(const FeatureMatrix& features) const {
  const Model& m = fitted();
  if (features.cols() != m.dimensions) {
    throw std::invalid_argument("LR: features of the wrong dimension");
  }
  std::vector<int> levels(static_cast<std::size_t>(features.rows()));
  std::vector<feature_node> nodes;
  for (Eigen::Index r = 0; r < features.rows(); ++r) { // a dot product per class: not worth threads
    nodes.clear();
    append_liblinear_nodes(nodes, features.data() + r * features.cols(), features.cols(), parameters_.bias);
    levels[static_cast<std::size_t>(r)] = static_cast<int>(::predict(&m.view, nodes.data()));
  }
  return levels;
}

std::vector<DangerPmf> LogisticRegressionClassifier::predict_probabilities(const FeatureMatrix& features) const {
  const Model& m = fitted();
  if (features.cols() != m.dimensions) {
    throw std::invalid_argument("LR: features of the wrong dimension");
  }
  std::vector<DangerPmf> pmfs;
  std::vector<feature_node> nodes;
  std::vector<double> by_class(m.label.size());
  for (Eigen::Index r = 0; r < features.rows(); ++r) {
    nodes.clear();
    append_liblinear_nodes(nodes, features.data() + r * features.cols(), features.cols(), parameters_.bias);
    predict_probability(&m.view, nodes.data(), by_class.data());
    DangerPmf pmf{};
    for (std::size_t c = 0; c < m.label.size(); ++c) {
      pmf[static_cast<std::size_t>(m.label[c] - 1)] = by_class[c];
    }
    pmfs.push_back(pmf);
  }
  return pmfs;
}

void LogisticRegressionClassifier::save(const h5::Node& group) const {
  const Model& m = fitted();
  group.set_attribute("name", name());
  group.set_attribute("parameters", parameters_json());
  group.set_attribute("C", parameters_.C);
  group.set_attribute("tolerance", parameters_.tolerance);
  group.set_attribute("bias", parameters_.bias);
  group.write<std::int32_t>("labels", std::vector<std::int32_t>(m.label.begin(), m.label.end()));
  group.write("weights", m.w,
              {static_cast<hsize_t>(m.dimensions + 1), static_cast<hsize_t>(m.weight_vectors())});
}

std::unique_ptr<LogisticRegressionClassifier> LogisticRegressionClassifier::load(const h5::Node& group) {
  LogisticRegressionParameters parameters;
  parameters.C = group.double_attribute("C");
  parameters.tolerance = group.double_attribute("tolerance");
  parameters.bias = group.double_attribute("bias");
  auto classifier = std::make_unique<LogisticRegressionClassifier>(parameters);
  const auto labels = group.read<std::int32_t>("labels");
  if (labels.size() < 2 || labels.size() > static_cast<std::size_t>(kDangerLevels) ||
      !std::all_of(labels.begin(), labels.end(), [](std::int32_t level) { return is_danger_level(level); })) {
    group.fail("labels", "must be 2 to 5 danger levels");
  }
  auto m = std::make_unique<Model>();
  m->label.assign(labels.begin(), labels.end());
  std::vector<hsize_t> shape;
  m->w = group.read<double>("weights", &shape);
  if (shape.size() != 2 || shape[0] < 2 || shape[1] != static_cast<hsize_t>(m->weight_vectors())) {
    group.fail("weights", "must be a [dimensions + 1, weight vectors] matrix");
  }
  if (!std::all_of(m->w.begin(), m->w.end(), [](double v) { return std::isfinite(v); })) {
    group.fail("weights", "holds a value that is not finite");
  }
  m->dimensions = static_cast<int>(shape[0] - 1);
  m->bind(parameters.C, parameters.tolerance, parameters.bias);
  classifier->model_ = std::move(m);
  return classifier;
}

} // namespace hazsim
