#include "hazsim/language/linear_svm_classifier.hpp"

#include "c_rand_lock.hpp"

#include "hazsim/language/one_vs_one_vote.hpp"

#include "liblinear_input.hpp"

#include <linear.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <stdexcept>

namespace hazsim {
// One weight vector (dimensions + 1, the bias last) per pair, signed so that a positive decision
// value means the pair's lower level; `views` are the binary liblinear models predict_values reads.
struct LinearSvmClassifier::Model {
  int dimensions = 0;
  std::vector<int> classes;
  std::vector<std::vector<double>> weights;
  std::vector<int> binary_labels{+1, -1};
  std::vector<model> views;

  void bind(const LinearSvmParameters& parameters) {
    views.clear();
    for (std::vector<double>& w : weights) {
      model view{};
      view.param.solver_type = L2R_L1LOSS_SVC_DUAL;
      view.param.C = parameters.C;
      view.param.eps = parameters.tolerance;
      view.nr_class = 2;
      view.nr_feature = dimensions;
      view.w = w.data();
      view.label = binary_labels.data();
      view.bias = parameters.bias;
      views.push_back(view);
    }
  }

  std::vector<double> decisions(const feature_node* x) const {
    std::vector<double> values(views.size());
    for (std::size_t p = 0; p < views.size(); ++p) {
      predict_values(&views[p], x, &values[p]);
    }
    return values;
  }
};

LinearSvmClassifier::LinearSvmClassifier(std::string name, LinearSvmParameters parameters, std::uint64_t seed)
    : name_(std::move(name)), parameters_(parameters), seed_(seed) {
  silence_liblinear();
}

LinearSvmClassifier::~LinearSvmClassifier() = default;

const LinearSvmClassifier::Model& LinearSvmClassifier::fitted() const {
  if (!model_) {
    throw std::logic_error(name_ + ": not fitted");
  }
  return *model_;
}

const std::vector<int>& LinearSvmClassifier::classes() const { return fitted().classes; }

std::string LinearSvmClassifier::parameters_json() const {
  nlohmann::ordered_json json;
  json["library"] = "liblinear " + std::to_string(LIBLINEAR_VERSION);
  json["solver"] = "L2R_L1LOSS_SVC_DUAL (-s 3, dual coordinate descent)";
  json["type"] = "C-SVC";
  json["kernel"] = "linear";
  json["C"] = parameters_.C;
  json["tolerance"] = parameters_.tolerance;
  json["bias"] = parameters_.bias;
  json["multiclass"] = "one-vs-one, libsvm's vote, ties to the lower level";
  json["seed"] = seed_;
  return json.dump();
}

void LinearSvmClassifier::fit(const FeatureMatrix& features, std::span<const int> labels) {
  if (static_cast<std::size_t>(features.rows()) != labels.size() || features.rows() == 0 || features.cols() == 0) {
    throw std::invalid_argument(name_ + " fit: features and labels differ in length, or are empty");
  }
  for (int label : labels) {
    if (!is_danger_level(label)) {
      throw std::invalid_argument(name_ + " fit: label outside 1..5");
    }
  }
  // Rows by level, each level's rows in their original order (as libsvm groups them).
  std::vector<std::size_t> order(labels.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return labels[a] < labels[b]; });
  std::vector<feature_node> nodes;
  std::vector<std::size_t> begin;
  auto m = std::make_unique<Model>();
  m->dimensions = static_cast<int>(features.cols());
  std::vector<std::size_t> class_start;
  for (std::size_t position = 0; position < order.size(); ++position) {
    const int level = labels[order[position]];
    if (m->classes.empty() || m->classes.back() != level) {
      m->classes.push_back(level);
      class_start.push_back(position);
    }
    begin.push_back(nodes.size());
    append_liblinear_nodes(nodes, features.data() + static_cast<Eigen::Index>(order[position]) * features.cols(),
                 features.cols(), parameters_.bias);
  }
  if (m->classes.size() < 2) {
    throw std::invalid_argument(name_ + ": fit needs at least two danger levels");
  }
  class_start.push_back(order.size());
  std::vector<feature_node*> rows;
  for (std::size_t b : begin) {
    rows.push_back(nodes.data() + b);
  }

  parameter param{};
  param.solver_type = L2R_L1LOSS_SVC_DUAL;
  param.eps = parameters_.tolerance;
  param.C = parameters_.C;
  const std::size_t k = m->classes.size();
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j) {
      std::vector<feature_node*> x(rows.begin() + static_cast<std::ptrdiff_t>(class_start[i]),
                                   rows.begin() + static_cast<std::ptrdiff_t>(class_start[i + 1]));
      x.insert(x.end(), rows.begin() + static_cast<std::ptrdiff_t>(class_start[j]),
               rows.begin() + static_cast<std::ptrdiff_t>(class_start[j + 1]));
      std::vector<double> y(class_start[i + 1] - class_start[i], +1.0);
      y.resize(x.size(), -1.0);
      problem prob{};
      prob.l = static_cast<int>(x.size());
      prob.n = m->dimensions + 1;
      prob.y = y.data();
      prob.x = x.data();
      prob.bias = parameters_.bias;
      if (const char* problem_text = check_parameter(&prob, &param)) {
        throw std::logic_error(name_ + ": liblinear refused its parameters: " + problem_text);
      }
      model* trained = nullptr;
      {
        // The dual solver draws its visiting order with rand(): seeded, one such fit at a time.
        const std::lock_guard lock(c_rand_mutex());
        std::srand(static_cast<unsigned>(seed_ ^ (seed_ >> 32)));
        trained = train(&prob, &param);
      }
      // Class i's rows come first, so liblinear's first label is +1 and a positive value means i.
      const double sign = trained->label[0] == +1 ? 1.0 : -1.0;
      std::vector<double> w(trained->w, trained->w + m->dimensions + 1);
      free_and_destroy_model(&trained);
      for (double& value : w) {
        value *= sign;
      }
      m->weights.push_back(std::move(w));
    }
  }
  m->bind(parameters_);
  model_ = std::move(m);
}

std::vector<int> LinearSvmClassifier::predict(const FeatureMatrix& features) const {
  const Model& m = fitted();
  if (features.cols() != m.dimensions) {
    throw std::invalid_argument(name_ + ": features of the wrong dimension");
  }
  std::vector<int> levels(static_cast<std::size_t>(features.rows()));
  std::vector<feature_node> nodes;
  for (Eigen::Index r = 0; r < features.rows(); ++r) { // 10 dot products per row: not worth threads
    nodes.clear();
    append_liblinear_nodes(nodes, features.data() + r * features.cols(), features.cols(), parameters_.bias);
    levels[static_cast<std::size_t>(r)] = one_vs_one_vote(m.classes, m.decisions(nodes.data()));
  }
  return levels;
}

std::vector<double> LinearSvmClassifier::decision_values(std::span<const double> features) const {
  const Model& m = fitted();
  if (features.size() != static_cast<std::size_t>(m.dimensions)) {
    throw std::invalid_argument(name_ + ": feature vector of the wrong length");
  }
  std::vector<feature_node> nodes;
  append_liblinear_nodes(nodes, features.data(), m.dimensions, parameters_.bias);
  return m.decisions(nodes.data());
}

void LinearSvmClassifier::save(const h5::Node& group) const {
  const Model& m = fitted();
  group.set_attribute("name", name_);
  group.set_attribute("solver", "liblinear");
  group.set_attribute("parameters", parameters_json());
  group.set_attribute("C", parameters_.C);
  group.set_attribute("tolerance", parameters_.tolerance);
  group.set_attribute("bias", parameters_.bias);
  group.set_attribute("seed", static_cast<std::int64_t>(seed_));
  group.write<std::int32_t>("labels", std::vector<std::int32_t>(m.classes.begin(), m.classes.end()));
  std::vector<double> flat;
  for (const std::vector<double>& w : m.weights) {
    flat.insert(flat.end(), w.begin(), w.end());
  }
  group.write("weights", flat, {static_cast<hsize_t>(m.weights.size()), static_cast<hsize_t>(m.dimensions + 1)});
}

std::unique_ptr<LinearSvmClassifier> LinearSvmClassifier::load(const h5::Node& group) {
  LinearSvmParameters parameters;
  parameters.C = group.double_attribute("C");
  parameters.tolerance = group.double_attribute("tolerance");
  parameters.bias = group.double_attribute("bias");
  const std::int64_t seed = group.int_attribute("seed");
  auto classifier =
      std::make_unique<LinearSvmClassifier>(group.string_attribute("name"), parameters, static_cast<std::uint64_t>(seed));
  const auto labels = group.read<std::int32_t>("labels");
  if (labels.size() < 2 || labels.size() > static_cast<std::size_t>(kDangerLevels) ||
      !std::all_of(labels.begin(), labels.end(), [](std::int32_t level) { return is_danger_level(level); }) ||
      !std::is_sorted(labels.begin(), labels.end()) ||
      std::adjacent_find(labels.begin(), labels.end()) != labels.end()) {
    group.fail("labels", "must be 2 to 5 distinct danger levels, ascending");
  }
  auto m = std::make_unique<Model>();
  m->classes.assign(labels.begin(), labels.end());
  const std::size_t pairs = m->classes.size() * (m->classes.size() - 1) / 2;
  std::vector<hsize_t> shape;
  const std::vector<double> flat = group.read<double>("weights", &shape);
  if (shape.size() != 2 || shape[0] != pairs || shape[1] < 2) {
    group.fail("weights", "must be a [pairs, dimensions + 1] matrix");
  }
  if (!std::all_of(flat.begin(), flat.end(), [](double v) { return std::isfinite(v); })) {
    group.fail("weights", "holds a value that is not finite");
  }
  m->dimensions = static_cast<int>(shape[1] - 1);
  for (std::size_t p = 0; p < pairs; ++p) {
    m->weights.emplace_back(flat.begin() + static_cast<std::ptrdiff_t>(p * shape[1]),
                            flat.begin() + static_cast<std::ptrdiff_t>((p + 1) * shape[1]));
  }
  m->bind(parameters);
  classifier->model_ = std::move(m);
  return classifier;
}

} // namespace hazsim
