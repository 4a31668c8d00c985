#include "hazsim/language/svm_classifier.hpp"

#include "svm_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string_view>

namespace hazsim {
namespace {

SvmKernel parse_kernel(const h5::Node& group) {
  const std::string kernel = group.string_attribute("kernel");
  for (SvmKernel k : {SvmKernel::linear, SvmKernel::polynomial, SvmKernel::rbf}) {
    if (kernel == svm_kernel_name(k)) {
      return k;
    }
  }
  group.fail("", "unknown SVM kernel '" + kernel + "'");
}

void require_finite(const h5::Node& group, std::string_view name, const std::vector<double>& values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      group.fail(name, "element " + std::to_string(i) + " is not finite");
    }
  }
}

std::vector<int> read_labels(const h5::Node& group) {
  const auto labels = group.read<std::int32_t>("labels");
  if (labels.size() < 2 || labels.size() > static_cast<std::size_t>(kDangerLevels) ||
      !std::is_sorted(labels.begin(), labels.end()) || std::adjacent_find(labels.begin(), labels.end()) != labels.end() ||
      !std::all_of(labels.begin(), labels.end(), [](std::int32_t level) { return is_danger_level(level); })) {
    group.fail("labels", "must be 2 to 5 distinct ascending danger levels");
  }
  return {labels.begin(), labels.end()};
}

} // namespace

void SvmClassifier::save(const h5::Node& group) const {
  const Model& model = fitted();
  group.set_attribute("name", name_);
  group.set_attribute("parameters", parameters_json());
  group.set_attribute("kernel", svm_kernel_name(parameters_.kernel));
  group.set_attribute("C", parameters_.C);
  group.set_attribute("gamma", model.kernel.gamma);
  group.set_attribute("degree", static_cast<std::int64_t>(parameters_.degree));
  group.set_attribute("coef0", parameters_.coef0);
  group.set_attribute("tolerance", parameters_.tolerance);
  group.set_attribute("shrinking", static_cast<std::int64_t>(parameters_.shrinking));
  group.set_attribute("probability_seed", static_cast<std::int64_t>(settings_.seed));
  std::vector<double> coefficients;
  for (const auto& row : model.coefficients) {
    coefficients.insert(coefficients.end(), row.begin(), row.end());
  }
  group.write<std::int32_t>("labels", std::vector<std::int32_t>(model.label.begin(), model.label.end()));
  group.write<std::int32_t>("support_counts",
                            std::vector<std::int32_t>(model.support_count.begin(), model.support_count.end()));
  group.write("basis", std::vector<double>(model.basis.data(), model.basis.data() + model.basis.size()),
              {static_cast<hsize_t>(model.basis.rows()), static_cast<hsize_t>(model.basis.cols())});
  group.write<std::int32_t>("support_vector_basis",
                            std::vector<std::int32_t>(model.sv_basis.begin(), model.sv_basis.end()));
  group.write("coefficients", coefficients,
              {static_cast<hsize_t>(model.classes() - 1), static_cast<hsize_t>(model.support_vectors())});
  group.write("rho", model.rho);
  if (has_probabilities()) {
    group.write("probability_a", model.probability_a);
    group.write("probability_b", model.probability_b);
  }
}

std::unique_ptr<SvmClassifier> SvmClassifier::load(const h5::Node& group) {
  SvmParameters parameters;
  parameters.kernel = parse_kernel(group);
  parameters.C = group.double_attribute("C");
  parameters.degree = static_cast<int>(group.int_attribute("degree"));
  parameters.coef0 = group.double_attribute("coef0");
  parameters.tolerance = group.double_attribute("tolerance");
  parameters.shrinking = group.int_attribute("shrinking") != 0;
  ClassifierSettings settings;
  settings.probabilities = group.has("probability_a");
  settings.seed = static_cast<std::uint64_t>(group.int_attribute("probability_seed"));

  auto model = std::make_unique<Model>();
  model->kernel = SvmKernelFunction{parameters.kernel, group.double_attribute("gamma"), parameters.degree, parameters.coef0};
  model->label = read_labels(group);
  const std::size_t k = model->label.size();
  std::vector<hsize_t> shape;
  const auto basis = group.read<double>("basis", &shape);
  if (shape.size() != 2 || shape[0] == 0 || shape[1] == 0) {
    group.fail("basis", "must be a non-empty [vectors, dimensions] matrix");
  }
  require_finite(group, "basis", basis);
  model->basis = Eigen::Map<const FeatureMatrix>(basis.data(), static_cast<Eigen::Index>(shape[0]),
                                                 static_cast<Eigen::Index>(shape[1]));
  const auto sv_basis = group.read<std::int32_t>("support_vector_basis");
  const std::size_t l = sv_basis.size();
  for (std::size_t s = 0; s < l; ++s) {
    if (sv_basis[s] < 0 || static_cast<hsize_t>(sv_basis[s]) >= shape[0]) {
      group.fail("support_vector_basis", "element " + std::to_string(s) + " is not a row of basis");
    }
  }
  model->sv_basis.assign(sv_basis.begin(), sv_basis.end());
  const auto counts = group.read_shaped<std::int32_t>("support_counts", {k});
  if (std::any_of(counts.begin(), counts.end(), [](std::int32_t c) { return c < 0; }) ||
      static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), 0LL)) != l) {
    group.fail("support_counts", "must be non-negative and sum to the number of support vectors");
  }
  model->support_count.assign(counts.begin(), counts.end());
  const std::size_t pairs = k * (k - 1) / 2;
  const auto coefficients = group.read_shaped<double>("coefficients", {k - 1, l});
  model->rho = group.read_shaped<double>("rho", {pairs});
  require_finite(group, "coefficients", coefficients);
  require_finite(group, "rho", model->rho);
  for (std::size_t row = 0; row + 1 < k; ++row) {
    model->coefficients.emplace_back(coefficients.begin() + static_cast<std::ptrdiff_t>(row * l),
                                     coefficients.begin() + static_cast<std::ptrdiff_t>((row + 1) * l));
  }
  if (settings.probabilities) {
    model->probability_a = group.read_shaped<double>("probability_a", {pairs});
    model->probability_b = group.read_shaped<double>("probability_b", {pairs});
    require_finite(group, "probability_a", model->probability_a);
    require_finite(group, "probability_b", model->probability_b);
  }
  model->bind();
  auto classifier = std::make_unique<SvmClassifier>(group.string_attribute("name"), parameters, settings);
  classifier->model_ = std::move(model);
  return classifier;
}

} // namespace hazsim
