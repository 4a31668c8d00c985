#include "hazsim/language/classifier.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/language/knn_classifier.hpp"
#include "hazsim/language/logistic_regression.hpp"
#include "hazsim/language/svm_classifier.hpp"

#include "language_test_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <libsvm/svm.h>

#include <cmath>
#include <numeric>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

using testing::triangle_clusters;
using testing::TempDir;

FeatureMatrix rows(std::initializer_list<std::initializer_list<double>> values) {
  FeatureMatrix matrix(static_cast<Eigen::Index>(values.size()), static_cast<Eigen::Index>(values.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : values) {
    Eigen::Index c = 0;
    for (double v : row) {
      matrix(r, c++) = v;
    }
    ++r;
  }
  return matrix;
}

TEST(Classifiers, RegistryKnowsTheTableModelsAndRefusesOthers) {
  EXPECT_THAT(table_model_names(), ::testing::ElementsAre("1-NN", "3-NN", "5-NN", "11-NN", "LR", "SVM-linear",
                                                          "SVM-poly", "SVM-rbf"));
  for (const std::string& name : table_model_names()) {
    EXPECT_EQ(make_classifier(name)->name(), name);
  }
  EXPECT_THROW(make_classifier("SVM-sigmoid"), UsageError);
  EXPECT_THROW(make_classifier("2-NN "), UsageError);
}

TEST(Classifiers, EveryModelSeparatesClustersAndGivesPmfs) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(30, features, labels);
  const FeatureMatrix queries = rows({{0, 0}, {4, 4.1}, {8, -0.1}, {-1, 0}, {9, 0}});
  ClassifierSettings settings;
  settings.probabilities = true;
  for (const std::string& name : table_model_names()) {
    SCOPED_TRACE(name);
    const auto model = make_classifier(name, settings);
    model->fit(features, labels);
    EXPECT_THAT(model->predict(queries), ::testing::ElementsAre(1, 3, 5, 1, 5));
    ASSERT_TRUE(model->has_probabilities());
    for (const DangerPmf& pmf : model->predict_probabilities(queries)) {
      EXPECT_NEAR(std::accumulate(pmf.begin(), pmf.end(), 0.0), 1.0, 1e-9);
      EXPECT_EQ(pmf[1], 0.0); // levels 2 and 4 never occur in training
      EXPECT_EQ(pmf[3], 0.0);
    }
  }
}

TEST(Knn, VotesOfTheKNearestWithTiesToTheLowerLevel) {
  const FeatureMatrix train = rows({{0.0}, {1.0}, {2.0}, {10.0}, {11.0}});
  const std::vector<int> labels{4, 2, 2, 5, 1};
  NearestNeighbourClassifier one(1, 1), three(3, 1), two(2, 1);
  one.fit(train, labels);
  three.fit(train, labels);
  two.fit(train, labels);
  const FeatureMatrix queries = rows({{0.2}, {1.4}, {10.6}, {10.4}});
  EXPECT_THAT(one.predict(queries), ::testing::ElementsAre(4, 2, 1, 5));
  // 3-NN: {4, 2, 2} → 2; {2, 2, 4} → 2; {1, 5, 2} and {5, 1, 2}: three-way ties → the lowest, 1.
  EXPECT_THAT(three.predict(queries), ::testing::ElementsAre(2, 2, 1, 1));
  // 2-NN: {4, 2} → 2 (tie); {2, 2} → 2; {1, 5} and {5, 1} → 1 (ties).
  EXPECT_THAT(two.predict(queries), ::testing::ElementsAre(2, 2, 1, 1));
  EXPECT_THAT(three.neighbour_votes(rows({{4.0}}))[0], ::testing::ElementsAre(0, 2, 0, 1, 0));
}

TEST(Knn, EquidistantTuplesAreASeededRandomSample) {
  // One vector rated 1 by one annotator and 5 by three: 1-NN answers with one of those ratings.
  const FeatureMatrix train = rows({{1, 1}, {1, 1}, {1, 1}, {1, 1}, {9, 9}});
  const std::vector<int> labels{1, 5, 5, 5, 3};
  const FeatureMatrix query = rows({{1.1, 0.9}});
  int ones = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    NearestNeighbourClassifier model(1, seed);
    model.fit(train, labels);
    const int level = model.predict(query)[0];
    ASSERT_TRUE(level == 1 || level == 5);
    ones += level == 1 ? 1 : 0;
    NearestNeighbourClassifier again(1, seed);
    again.fit(train, labels);
    EXPECT_EQ(again.predict(query)[0], level) << "seed " << seed; // reproducible
  }
  EXPECT_GT(ones, 25); // about 50 of 200: each of the four tuples equally likely
  EXPECT_LT(ones, 80);
  NearestNeighbourClassifier all_four(4, 1);
  all_four.fit(train, labels);
  EXPECT_THAT(all_four.neighbour_votes(query)[0], ::testing::ElementsAre(1, 0, 0, 0, 3));
  EXPECT_EQ(all_four.predict(query)[0], 5);
}

TEST(Svm, ScaleGammaIsOneOverColumnsTimesVariance) {
  EXPECT_DOUBLE_EQ(scale_gamma(rows({{0, 2}, {0, 2}})), 0.5); // values 0,2,0,2: variance 1
  EXPECT_DOUBLE_EQ(scale_gamma(rows({{3, 3}})), 1.0);          // no variance: 1, as scikit-learn
}

TEST(Svm, KernelMatrixIsTheKernel) {
  const FeatureMatrix a = rows({{1, 2}, {0, 1}});
  const FeatureMatrix b = rows({{1, 0}, {1, 2}, {-1, 3}});
  const SvmKernelFunction rbf{SvmKernel::rbf, 0.25, 3, 0};
  const SvmKernelFunction poly{SvmKernel::polynomial, 0.5, 3, 1};
  const SvmKernelFunction linear{SvmKernel::linear, 1, 3, 0};
  const Eigen::MatrixXd k_rbf = rbf.matrix(a, b), k_poly = poly.matrix(a, b), k_linear = linear.matrix(a, b);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = 0; j < b.rows(); ++j) {
      const double dot = a.row(i).dot(b.row(j));
      EXPECT_NEAR(k_rbf(i, j), std::exp(-0.25 * (a.row(i) - b.row(j)).squaredNorm()), 1e-14);
      EXPECT_NEAR(k_poly(i, j), std::pow(0.5 * dot + 1, 3), 1e-12);
      EXPECT_DOUBLE_EQ(k_linear(i, j), dot);
    }
  }
  EXPECT_EQ(k_rbf(0, 1), 1.0); // identical vectors: exactly 1
}

TEST(Svm, LinearKernelFindsTheMaximumMarginBoundary) {
  // Two classes at x = −2, −1 and x = 1, 2: the boundary is x = 0 and the margin points have
  // decision values ±1.
  const FeatureMatrix train = rows({{-2}, {-1}, {1}, {2}});
  const std::vector<int> labels{2, 2, 4, 4};
  SvmParameters parameters;
  parameters.kernel = SvmKernel::linear;
  parameters.C = 100;
  SvmClassifier model("SVM-linear", parameters, {});
  model.fit(train, labels);
  EXPECT_THAT(model.predict(rows({{-0.1}, {0.1}, {-5}, {5}})), ::testing::ElementsAre(2, 4, 2, 4));
  EXPECT_NEAR(model.decision_values(std::vector<double>{-1})[0], 1.0, 1e-3); // positive for level 2
  EXPECT_NEAR(model.decision_values(std::vector<double>{1})[0], -1.0, 1e-3);
  EXPECT_NEAR(model.decision_values(std::vector<double>{0})[0], 0.0, 1e-3);
  EXPECT_EQ(model.support_vector_count(), 2u);
}

// libsvm with its own kernel evaluation, as scikit-learn's SVC would call it: the decision values
// of every query.
std::vector<std::vector<double>> libsvm_reference(const FeatureMatrix& train, const std::vector<int>& labels,
                                  const FeatureMatrix& queries, int kernel, double gamma) {
  auto nodes_of = [](const FeatureMatrix& m, Eigen::Index r) {
    std::vector<svm_node> nodes;
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      nodes.push_back({static_cast<int>(c + 1), m(r, c)});
    }
    nodes.push_back({-1, 0});
    return nodes;
  };
  std::vector<std::vector<svm_node>> storage;
  std::vector<svm_node*> x;
  std::vector<double> y;
  // Presented in level order, as hazsim does, so that both use the same class order.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(train.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return labels[a] < labels[b]; });
  for (Eigen::Index r : order) {
    storage.push_back(nodes_of(train, r));
    y.push_back(labels[static_cast<std::size_t>(r)]);
  }
  for (auto& s : storage) {
    x.push_back(s.data());
  }
  svm_problem problem{static_cast<int>(y.size()), y.data(), x.data()};
  svm_parameter param{};
  param.svm_type = C_SVC;
  param.kernel_type = kernel;
  param.degree = 3;
  param.gamma = gamma;
  param.cache_size = 10;
  param.eps = 1e-3;
  param.C = 1;
  param.shrinking = 1;
  svm_model* model = svm_train(&problem, &param);
  std::vector<std::vector<double>> decisions;
  for (Eigen::Index q = 0; q < queries.rows(); ++q) {
    const auto nodes = nodes_of(queries, q);
    decisions.emplace_back(10);
    svm_predict_values(model, nodes.data(), decisions.back().data());
  }
  svm_free_and_destroy_model(&model);
  return decisions;
}

TEST(Svm, PrecomputedKernelGivesLibsvmsOwnModelBitForBit) {
  // Overlapping classes with repeated points, as in the word data.
  FeatureMatrix train(120, 3);
  std::vector<int> labels;
  RandomStream stream(11, RandomPurpose::test);
  for (Eigen::Index r = 0; r < train.rows(); ++r) {
    const int level = 1 + static_cast<int>(stream.below(5));
    for (Eigen::Index c = 0; c < 3; ++c) {
      train(r, c) = r % 4 == 3 ? train(r - 1, c) : 0.4 * level * (c == 0 ? 1 : 0.5) + stream.normal();
    }
    labels.push_back(level);
  }
  FeatureMatrix queries(200, 3);
  for (Eigen::Index i = 0; i < queries.size(); ++i) {
    queries.data()[i] = 1.5 * stream.normal() + 0.6;
  }
  const double gamma = scale_gamma(train);
  const std::vector<std::pair<std::string, int>> kernels{{"SVM-linear", LINEAR}, {"SVM-poly", POLY}, {"SVM-rbf", RBF}};
  for (const auto& [name, kernel] : kernels) {
    SCOPED_TRACE(name);
    SvmParameters parameters;
    parameters.kernel = name == "SVM-linear" ? SvmKernel::linear : name == "SVM-poly" ? SvmKernel::polynomial : SvmKernel::rbf;
    SvmClassifier model(name, parameters, {});
    model.fit(train, labels);
    const auto reference = libsvm_reference(train, labels, queries, kernel, gamma);
    for (Eigen::Index q = 0; q < queries.rows(); ++q) {
      const std::span<const double> x(queries.data() + q * queries.cols(), 3);
      ASSERT_EQ(model.decision_values(x), reference[static_cast<std::size_t>(q)]) << "query " << q;
    }
  }
}

TEST(Svm, ParallelBinaryProblemsAssembleLibsvmsOwnModel) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(25, features, labels, 5);
  for (Eigen::Index r = 0; r < features.rows(); r += 7) {
    labels[static_cast<std::size_t>(r)] = 2 + static_cast<int>(r % 3); // noise, and levels 2 and 4
  }
  SvmClassifier pairs("SVM-rbf", {}, {});       // binary problems as parallel tasks
  ClassifierSettings with_probabilities;
  with_probabilities.probabilities = true;
  SvmClassifier whole("SVM-rbf", {}, with_probabilities); // one svm_train call (-b 1)
  pairs.fit(features, labels);
  whole.fit(features, labels);
  EXPECT_EQ(pairs.support_vector_count(), whole.support_vector_count());
  for (Eigen::Index r = 0; r < features.rows(); ++r) {
    const std::span<const double> x(features.data() + r * features.cols(), 2);
    EXPECT_EQ(pairs.decision_values(x), whole.decision_values(x)); // bit for bit
  }
  EXPECT_EQ(pairs.predict(features), whole.predict(features));
}

TEST(Svm, SameResultsOnAnyNumberOfThreads) {
#ifdef _OPENMP
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(40, features, labels, 9);
  for (Eigen::Index r = 0; r < features.rows(); r += 5) {
    labels[static_cast<std::size_t>(r)] = 1 + static_cast<int>(r % 5);
  }
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  SvmClassifier one("SVM-poly", {SvmKernel::polynomial}, {});
  one.fit(features, labels);
  omp_set_num_threads(std::max(threads, 2));
  SvmClassifier many("SVM-poly", {SvmKernel::polynomial}, {});
  many.fit(features, labels);
  omp_set_num_threads(threads);
  for (Eigen::Index r = 0; r < features.rows(); ++r) {
    const std::span<const double> x(features.data() + r * features.cols(), 2);
    EXPECT_EQ(one.decision_values(x), many.decision_values(x));
  }
#else
  GTEST_SKIP() << "built without OpenMP";
#endif
}

TEST(Svm, ProbabilitiesAreSeededAndReproducible) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(20, features, labels, 4);
  ClassifierSettings settings;
  settings.probabilities = true;
  settings.seed = 3;
  SvmClassifier a("SVM-rbf", {}, settings), b("SVM-rbf", {}, settings);
  a.fit(features, labels);
  b.fit(features, labels);
  EXPECT_EQ(a.predict_probabilities(features)[0], b.predict_probabilities(features)[0]);
  SvmClassifier plain("SVM-rbf", {}, {});
  plain.fit(features, labels);
  EXPECT_FALSE(plain.has_probabilities());
  EXPECT_THROW(plain.predict_probabilities(features), std::logic_error);
}

TEST(Classifiers, RefuseBadTrainingData) {
  const FeatureMatrix two = rows({{0}, {1}});
  for (const std::string& name : table_model_names()) {
    SCOPED_TRACE(name);
    EXPECT_THROW(make_classifier(name)->fit(two, std::vector<int>{1}), std::invalid_argument);
    EXPECT_THROW(make_classifier(name)->fit(two, std::vector<int>{1, 6}), std::invalid_argument);
    EXPECT_THROW(make_classifier(name)->predict(two), std::logic_error); // not fitted
  }
}

TEST(Classifiers, SaveAndLoadGiveTheSameAnswers) {
  TempDir dir;
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(15, features, labels, 8);
  labels[3] = 2;
  labels[20] = 4;
  const FeatureMatrix queries = (features.topRows(40).array() + 0.3).matrix();
  ClassifierSettings settings;
  settings.probabilities = true;
  const h5::Node file = h5::Node::create_file(dir / "models.h5");
  for (const std::string& name : table_model_names()) {
    SCOPED_TRACE(name);
    const auto model = make_classifier(name, settings);
    model->fit(features, labels);
    const h5::Node group = file.create_group(name);
    model->save(group);
    const auto loaded = load_classifier(group);
    EXPECT_EQ(loaded->name(), name);
    EXPECT_EQ(loaded->parameters_json(), model->parameters_json());
    EXPECT_EQ(loaded->predict(queries), model->predict(queries));
    EXPECT_EQ(loaded->predict_probabilities(queries), model->predict_probabilities(queries));
  }
}

TEST(Classifiers, LoadingRefusesAnUnknownModel) {
  TempDir dir;
  const h5::Node file = h5::Node::create_file(dir / "m.h5");
  const h5::Node group = file.create_group("model");
  group.set_attribute("name", "Perceptron");
  EXPECT_THROW(load_classifier(group), InputError);
}

TEST(LogisticRegression, OneVsRestProbabilitiesFavourTheRightLevel) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(30, features, labels, 6);
  LogisticRegressionClassifier model;
  model.fit(features, labels);
  const auto pmfs = model.predict_probabilities(rows({{0, 0}, {8, 0}}));
  EXPECT_GT(pmfs[0][0], 0.8);
  EXPECT_GT(pmfs[1][4], 0.8);
  EXPECT_THAT(model.parameters_json(), ::testing::HasSubstr("one-vs-rest"));
}

} // namespace
} // namespace hazsim
