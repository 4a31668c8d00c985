#include "hazsim/language/svm_classifier.hpp"

#include "c_rand_lock.hpp"
#include "svm_model.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/parallel_tasks.hpp"

#include <libsvm/svm.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

namespace hazsim {
namespace {

void print_nothing(const char*) {}

void silence_libsvm() {
  static std::once_flag once; // libsvm's print hook is process-wide; set it once, before any fit
  std::call_once(once, [] { svm_set_print_string_function(&print_nothing); });
}

void check_training_data(const FeatureMatrix& features, std::span<const int> labels, const std::string& name) {
  if (static_cast<std::size_t>(features.rows()) != labels.size()) {
    throw std::invalid_argument(name + " fit: features and labels differ in length");
  }
  if (features.rows() == 0 || features.cols() == 0) {
    throw std::invalid_argument(name + " fit: no training data");
  }
  for (int label : labels) {
    if (!is_danger_level(label)) {
      throw std::invalid_argument(name + " fit: label outside 1..5");
    }
  }
}

// The distinct rows of a matrix (exact bytes), in order of first appearance.
struct DistinctRows {
  FeatureMatrix vectors;
  std::vector<std::uint32_t> of_row;

  explicit DistinctRows(const FeatureMatrix& features) {
    const auto width = static_cast<std::size_t>(features.cols()) * sizeof(double);
    std::unordered_map<std::string_view, std::uint32_t> index;
    std::vector<Eigen::Index> first;
    for (Eigen::Index r = 0; r < features.rows(); ++r) {
      const std::string_view bytes(reinterpret_cast<const char*>(features.data() + r * features.cols()), width);
      const auto [it, inserted] = index.emplace(bytes, static_cast<std::uint32_t>(first.size()));
      if (inserted) {
        first.push_back(r);
      }
      of_row.push_back(it->second);
    }
    vectors.resize(static_cast<Eigen::Index>(first.size()), features.cols());
    for (std::size_t v = 0; v < first.size(); ++v) {
      vectors.row(static_cast<Eigen::Index>(v)) = features.row(first[v]);
    }
  }
};

// libsvm's precomputed-kernel rows: for vector i, {0, i + 1} (its serial number), then
// {j, K(i, j)} for j = 1..n, then the terminator. libsvm reads K(i, j) as row_i[serial_j].
class PrecomputedRows {
public:
  explicit PrecomputedRows(const Eigen::MatrixXd& kernel)
      : width_(static_cast<std::size_t>(kernel.cols()) + 2), nodes_(static_cast<std::size_t>(kernel.rows()) * width_) {
    for (Eigen::Index i = 0; i < kernel.rows(); ++i) {
      write_row(row(static_cast<std::size_t>(i)), static_cast<double>(i + 1), kernel.row(i));
    }
  }
  svm_node* row(std::size_t i) { return nodes_.data() + i * width_; }

  //! Fills one row: serial number, then the kernel values.
  template <class Values> static void write_row(svm_node* out, double serial, const Values& values) {
    out[0] = svm_node{0, serial};
    for (Eigen::Index j = 0; j < values.size(); ++j) {
      out[j + 1] = svm_node{static_cast<int>(j + 1), values(j)};
    }
    out[values.size() + 1] = svm_node{-1, 0.0};
  }

private:
  std::size_t width_;
  std::vector<svm_node> nodes_;
};

} // namespace

void SvmClassifier::Model::bind() {
  sv_nodes.clear();
  for (int b : sv_basis) {
    sv_nodes.push_back(svm_node{0, static_cast<double>(b + 1)});
    sv_nodes.push_back(svm_node{-1, 0.0});
  }
  sv_pointers.clear();
  for (std::size_t s = 0; s < sv_basis.size(); ++s) {
    sv_pointers.push_back(sv_nodes.data() + 2 * s);
  }
  coefficient_rows.clear();
  for (auto& row : coefficients) {
    coefficient_rows.push_back(row.data());
  }
  view = svm_model{};
  view.param.svm_type = C_SVC;
  view.param.kernel_type = PRECOMPUTED;
  view.param.probability = probability_a.empty() ? 0 : 1;
  view.nr_class = static_cast<int>(classes());
  view.l = static_cast<int>(support_vectors());
  view.SV = sv_pointers.data();
  view.sv_coef = coefficient_rows.data();
  view.rho = rho.data();
  view.probA = probability_a.empty() ? nullptr : probability_a.data();
  view.probB = probability_b.empty() ? nullptr : probability_b.data();
  view.label = label.data();
  view.nSV = support_count.data();
  view.free_sv = 0;
}

void SvmClassifier::Model::set_support_vectors(const FeatureMatrix& distinct,
                                              const std::vector<std::uint32_t>& distinct_of_sv) {
  std::vector<int> renumbered(static_cast<std::size_t>(distinct.rows()), -1);
  std::vector<Eigen::Index> kept;
  sv_basis.clear();
  for (std::uint32_t v : distinct_of_sv) {
    if (renumbered[v] < 0) {
      renumbered[v] = static_cast<int>(kept.size());
      kept.push_back(v);
    }
    sv_basis.push_back(renumbered[v]);
  }
  basis.resize(static_cast<Eigen::Index>(kept.size()), distinct.cols());
  for (std::size_t b = 0; b < kept.size(); ++b) {
    basis.row(static_cast<Eigen::Index>(b)) = distinct.row(kept[b]);
  }
}

std::vector<svm_node> SvmClassifier::Model::query_rows(const FeatureMatrix& queries) const {
  const Eigen::MatrixXd values = kernel.matrix(queries, basis);
  const auto width = static_cast<std::size_t>(basis.rows()) + 2;
  std::vector<svm_node> nodes(static_cast<std::size_t>(queries.rows()) * width);
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    PrecomputedRows::write_row(nodes.data() + static_cast<std::size_t>(q) * width, 0.0, values.row(q));
  }
  return nodes;
}

namespace {

struct LibsvmModelDeleter {
  void operator()(svm_model* model) const { svm_free_and_destroy_model(&model); }
};
using LibsvmModelPointer = std::unique_ptr<svm_model, LibsvmModelDeleter>;

// The training rows grouped by class, as svm_train groups them: classes in ascending level, rows
// of one class in their original order.
struct GroupedRows {
  std::vector<int> label;
  std::vector<std::size_t> start, count;
  std::vector<std::size_t> order; // original row of each grouped position

  explicit GroupedRows(std::span<const int> labels) {
    order.resize(labels.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return labels[a] < labels[b]; });
    for (std::size_t position = 0; position < order.size(); ++position) {
      const int level = labels[order[position]];
      if (label.empty() || label.back() != level) {
        label.push_back(level);
        start.push_back(position);
        count.push_back(0);
      }
      ++count.back();
    }
  }
};

// The kernel table holds (distinct vectors)² values: 2.6K words take 110 MB, 16K would take 4 GB.
const FeatureMatrix& require_affordable(const FeatureMatrix& distinct) {
  constexpr double kLimitBytes = 4e9;
  const auto n = static_cast<double>(distinct.rows());
  if (n * (n + 2) * sizeof(svm_node) > kLimitBytes) {
    throw UsageError("SVM: " + std::to_string(distinct.rows()) + " distinct training vectors need a " +
                     std::to_string(static_cast<long long>(n * (n + 2) * sizeof(svm_node) / 1e9)) +
                     " GB kernel table (limit 4 GB)");
  }
  return distinct;
}

// What every binary problem of one fit shares: the kernel rows of the distinct vectors and, per
// grouped training row, its row pointer and distinct vector.
struct TrainingSet {
  DistinctRows distinct;
  PrecomputedRows kernel_rows;
  GroupedRows groups;
  std::vector<svm_node*> x; // per grouped position

  TrainingSet(const FeatureMatrix& features, std::span<const int> labels, const SvmKernelFunction& kernel)
      : distinct(features), kernel_rows(kernel.gram(require_affordable(distinct.vectors))), groups(labels) {
    for (std::size_t row : groups.order) {
      x.push_back(kernel_rows.row(distinct.of_row[row]));
    }
  }
  std::uint32_t distinct_of(const svm_node* row) const { return static_cast<std::uint32_t>(row[0].value) - 1; }
};

// The solution of one binary problem (class i against class j): α·y per row of the pair, and ρ.
struct PairSolution {
  std::vector<double> alpha;
  double rho = 0;
};

PairSolution solve_pair(const TrainingSet& data, std::size_t i, std::size_t j, const svm_parameter& param) {
  const std::size_t ci = data.groups.count[i], cj = data.groups.count[j];
  std::vector<svm_node*> x;
  std::vector<double> y;
  x.reserve(ci + cj);
  for (std::size_t k = 0; k < ci; ++k) {
    x.push_back(data.x[data.groups.start[i] + k]);
    y.push_back(+1);
  }
  for (std::size_t k = 0; k < cj; ++k) {
    x.push_back(data.x[data.groups.start[j] + k]);
    y.push_back(-1);
  }
  svm_problem problem{static_cast<int>(x.size()), y.data(), x.data()};
  const LibsvmModelPointer binary(svm_train(&problem, &param));
  // Class i's rows come first, so libsvm's first class is +1 and its decision value is positive
  // for class i, exactly as in its own one-vs-one loop.
  if (binary->nr_class != 2 || binary->label[0] != +1) {
    throw std::logic_error("libsvm binary problem: unexpected class order");
  }
  PairSolution solution;
  solution.alpha.assign(ci + cj, 0.0);
  for (int s = 0; s < binary->l; ++s) {
    solution.alpha[static_cast<std::size_t>(binary->sv_indices[s] - 1)] = binary->sv_coef[0][s];
  }
  solution.rho = binary->rho[0];
  return solution;
}

// Assembles the one-vs-one model from the pair solutions as svm_train does: a row is a support
// vector when it has a non-zero α in any pair; classifier (i, j) keeps class i's coefficients in
// row j − 1 and class j's in row i.
void assemble(const TrainingSet& data, const std::vector<PairSolution>& solutions, SvmClassifier::Model& model) {
  const GroupedRows& groups = data.groups;
  const std::size_t k = groups.label.size();
  const std::size_t l = data.x.size();
  auto grouped_position = [&](std::size_t i, std::size_t j, std::size_t r) {
    return r < groups.count[i] ? groups.start[i] + r : groups.start[j] + (r - groups.count[i]);
  };
  std::vector<bool> nonzero(l, false);
  std::size_t p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j, ++p) {
      for (std::size_t r = 0; r < solutions[p].alpha.size(); ++r) {
        if (std::fabs(solutions[p].alpha[r]) > 0) {
          nonzero[grouped_position(i, j, r)] = true;
        }
      }
    }
  }
  model.label = groups.label;
  std::vector<std::size_t> sv_of_position(l, 0);
  std::vector<std::uint32_t> distinct_of_sv;
  for (std::size_t c = 0; c < k; ++c) {
    int support = 0;
    for (std::size_t position = groups.start[c]; position < groups.start[c] + groups.count[c]; ++position) {
      if (nonzero[position]) {
        sv_of_position[position] = distinct_of_sv.size();
        distinct_of_sv.push_back(data.distinct_of(data.x[position]));
        ++support;
      }
    }
    model.support_count.push_back(support);
  }
  model.set_support_vectors(data.distinct.vectors, distinct_of_sv);
  model.coefficients.assign(k - 1, std::vector<double>(distinct_of_sv.size(), 0.0));
  p = 0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = i + 1; j < k; ++j, ++p) {
      for (std::size_t r = 0; r < solutions[p].alpha.size(); ++r) {
        const std::size_t position = grouped_position(i, j, r);
        if (nonzero[position]) {
          model.coefficients[r < groups.count[i] ? j - 1 : i][sv_of_position[position]] = solutions[p].alpha[r];
        }
      }
      model.rho.push_back(solutions[p].rho);
    }
  }
}

// Takes over a model made by svm_train on the whole training set.
void adopt(const TrainingSet& data, const svm_model& trained, SvmClassifier::Model& model) {
  const auto k = static_cast<std::size_t>(trained.nr_class);
  const auto l = static_cast<std::size_t>(trained.l);
  const std::size_t pairs = k * (k - 1) / 2;
  model.label.assign(trained.label, trained.label + k);
  model.support_count.assign(trained.nSV, trained.nSV + k);
  model.rho.assign(trained.rho, trained.rho + pairs);
  if (trained.probA != nullptr && trained.probB != nullptr) {
    model.probability_a.assign(trained.probA, trained.probA + pairs);
    model.probability_b.assign(trained.probB, trained.probB + pairs);
  }
  for (std::size_t row = 0; row + 1 < k; ++row) {
    model.coefficients.emplace_back(trained.sv_coef[row], trained.sv_coef[row] + l);
  }
  std::vector<std::uint32_t> distinct_of_sv;
  for (std::size_t s = 0; s < l; ++s) {
    distinct_of_sv.push_back(data.distinct_of(trained.SV[s]));
  }
  model.set_support_vectors(data.distinct.vectors, distinct_of_sv);
}

} // namespace

SvmClassifier::SvmClassifier(std::string name, SvmParameters parameters, ClassifierSettings settings)
    : name_(std::move(name)), parameters_(parameters), settings_(settings) {
  silence_libsvm();
}

SvmClassifier::~SvmClassifier() = default;

const SvmClassifier::Model& SvmClassifier::fitted() const {
  if (!model_) {
    throw std::logic_error(name_ + ": not fitted");
  }
  return *model_;
}

double SvmClassifier::gamma() const { return fitted().kernel.gamma; }
std::size_t SvmClassifier::support_vector_count() const { return fitted().support_vectors(); }
bool SvmClassifier::has_probabilities() const { return model_ && !model_->probability_a.empty(); }

std::string SvmClassifier::parameters_json() const {
  nlohmann::ordered_json json;
  json["library"] = "libsvm " + std::to_string(LIBSVM_VERSION) + " (precomputed kernel)";
  json["type"] = "C-SVC";
  json["kernel"] = svm_kernel_name(parameters_.kernel);
  json["C"] = parameters_.C;
  if (parameters_.kernel != SvmKernel::linear) {
    json["gamma"] = "scale";
    if (model_) {
      json["gamma_value"] = model_->kernel.gamma;
    }
  }
  if (parameters_.kernel == SvmKernel::polynomial) {
    json["degree"] = parameters_.degree;
    json["coef0"] = parameters_.coef0;
  }
  json["tolerance"] = parameters_.tolerance;
  json["shrinking"] = parameters_.shrinking;
  json["multiclass"] = "one-vs-one, vote ties to the lower level";
  json["probability"] = settings_.probabilities;
  if (settings_.probabilities) {
    json["probability_seed"] = settings_.seed;
  }
  return json.dump();
}

void SvmClassifier::fit(const FeatureMatrix& features, std::span<const int> labels) {
  check_training_data(features, labels, name_);
  auto model = std::make_unique<Model>();
  model->kernel = SvmKernelFunction{parameters_.kernel, scale_gamma(features), parameters_.degree, parameters_.coef0};
  const TrainingSet data(features, labels, model->kernel);
  if (data.groups.label.size() < 2) {
    throw std::invalid_argument(name_ + ": fit needs at least two danger levels");
  }
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = PRECOMPUTED;
  param.cache_size = settings_.svm_cache_mb;
  param.eps = parameters_.tolerance;
  param.C = parameters_.C;
  param.shrinking = parameters_.shrinking ? 1 : 0;
  param.probability = 0;

  if (settings_.probabilities) {
    // libsvm's -b 1 draws its calibration folds with rand(): one such fit at a time, seeded.
    const std::lock_guard lock(c_rand_mutex()); // shared with liblinear's dual solver
    param.probability = 1;
    std::vector<double> y;
    for (std::size_t row : data.groups.order) {
      y.push_back(labels[row]);
    }
    svm_problem problem{static_cast<int>(y.size()), y.data(), const_cast<svm_node**>(data.x.data())};
    std::srand(static_cast<unsigned>(settings_.seed ^ (settings_.seed >> 32)));
    const LibsvmModelPointer trained(svm_train(&problem, &param));
    adopt(data, *trained, *model);
  } else {
    const std::size_t k = data.groups.label.size();
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < k; ++i) {
      for (std::size_t j = i + 1; j < k; ++j) {
        pairs.emplace_back(i, j);
      }
    }
    std::vector<PairSolution> solutions(pairs.size());
    run_tasks(pairs.size(), [&](std::size_t p) { solutions[p] = solve_pair(data, pairs[p].first, pairs[p].second, param); });
    assemble(data, solutions, *model);
  }
  model->bind();
  model_ = std::move(model);
}

namespace {
constexpr Eigen::Index kQueryBlock = 64;

// Calls per_query(row, kernel row) for every query, in parallel blocks.
template <class PerQuery>
void for_queries(const SvmClassifier::Model& model, const FeatureMatrix& features, const std::string& name,
                 PerQuery per_query) {
  if (features.cols() != model.dimensions()) {
    throw std::invalid_argument(name + ": features have " + std::to_string(features.cols()) + " columns, the model " +
                                std::to_string(model.dimensions()));
  }
  const auto blocks = static_cast<std::size_t>((features.rows() + kQueryBlock - 1) / kQueryBlock);
  const auto width = static_cast<std::size_t>(model.basis.rows()) + 2;
  run_tasks(blocks, [&](std::size_t block) {
    const Eigen::Index begin = static_cast<Eigen::Index>(block) * kQueryBlock;
    const Eigen::Index rows = std::min(kQueryBlock, features.rows() - begin);
    const std::vector<svm_node> nodes = model.query_rows(features.middleRows(begin, rows));
    for (Eigen::Index q = 0; q < rows; ++q) {
      per_query(static_cast<std::size_t>(begin + q), nodes.data() + static_cast<std::size_t>(q) * width);
    }
  });
}
} // namespace

std::vector<int> SvmClassifier::predict(const FeatureMatrix& features) const {
  const Model& model = fitted();
  std::vector<int> levels(static_cast<std::size_t>(features.rows()));
  for_queries(model, features, name_, [&](std::size_t row, const svm_node* x) {
    std::vector<double> decisions(model.rho.size()); // the level is the one-vs-one vote's
    levels[row] = static_cast<int>(svm_predict_values(&model.view, x, decisions.data()));
  });
  return levels;
}

std::vector<DangerPmf> SvmClassifier::predict_probabilities(const FeatureMatrix& features) const {
  const Model& model = fitted();
  if (!has_probabilities()) {
    throw std::logic_error(name_ + ": fitted without probabilities");
  }
  std::vector<DangerPmf> pmfs(static_cast<std::size_t>(features.rows()));
  for_queries(model, features, name_, [&](std::size_t row, const svm_node* x) {
    std::vector<double> by_class(model.classes());
    svm_predict_probability(&model.view, x, by_class.data());
    DangerPmf pmf{};
    for (std::size_t c = 0; c < model.classes(); ++c) {
      pmf[static_cast<std::size_t>(model.label[c] - 1)] = by_class[c];
    }
    pmfs[row] = pmf;
  });
  return pmfs;
}

std::vector<double> SvmClassifier::decision_values(std::span<const double> features) const {
  const Model& model = fitted();
  if (features.size() != static_cast<std::size_t>(model.dimensions())) {
    throw std::invalid_argument(name_ + ": feature vector of the wrong length");
  }
  const FeatureMatrix query = Eigen::Map<const FeatureMatrix>(features.data(), 1, model.dimensions());
  const std::vector<svm_node> x = model.query_rows(query);
  std::vector<double> values(model.rho.size());
  svm_predict_values(&model.view, x.data(), values.data());
  return values;
}

} // namespace hazsim
