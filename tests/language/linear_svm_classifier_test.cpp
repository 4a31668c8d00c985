// The liblinear one-vs-one linear SVM (linear_svm_classifier.hpp): a known separable problem, the
// one-vs-one vote over real pairs, seeded determinism also under concurrent fits, the registry's
// solver choice, and saving and loading.

#include "hazsim/language/linear_svm_classifier.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/language/one_vs_one_vote.hpp"

#include "language_test_data.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <thread>

namespace hazsim {
namespace {

using testing::triangle_clusters;
using testing::TempDir;

FeatureMatrix column(std::initializer_list<double> values) {
  FeatureMatrix matrix(static_cast<Eigen::Index>(values.size()), 1);
  Eigen::Index r = 0;
  for (double v : values) {
    matrix(r++, 0) = v;
  }
  return matrix;
}

std::vector<std::vector<double>> all_decisions(const LinearSvmClassifier& model, const FeatureMatrix& queries) {
  std::vector<std::vector<double>> values;
  for (Eigen::Index r = 0; r < queries.rows(); ++r) {
    values.push_back(model.decision_values(std::span<const double>(queries.data() + r * queries.cols(),
                                                                   static_cast<std::size_t>(queries.cols()))));
  }
  return values;
}

TEST(LinearSvm, SeparableTwoLevelsGetTheMaximumMarginBoundary) {
  // Levels 2 at x = −2, −1 and 4 at x = 1, 2: by symmetry the bias is 0 and w = −1 (positive for
  // the lower level), so the margin points have decision values ±1.
  LinearSvmClassifier model("SVM-linear", LinearSvmParameters{100, 1e-6, 1}, 1);
  model.fit(column({-2, -1, 1, 2}), std::vector<int>{2, 2, 4, 4});
  EXPECT_THAT(model.classes(), ::testing::ElementsAre(2, 4));
  EXPECT_THAT(model.predict(column({-0.1, 0.1, -5, 5})), ::testing::ElementsAre(2, 4, 2, 4));
  EXPECT_NEAR(model.decision_values(std::vector<double>{-1})[0], 1.0, 1e-4);
  EXPECT_NEAR(model.decision_values(std::vector<double>{1})[0], -1.0, 1e-4);
  EXPECT_NEAR(model.decision_values(std::vector<double>{0})[0], 0.0, 1e-4);
}

TEST(LinearSvm, SeparatesClustersOfThreeLevelsWithThreePairs) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(30, features, labels);
  LinearSvmClassifier model("SVM-linear", {}, 1);
  model.fit(features, labels);
  EXPECT_THAT(model.classes(), ::testing::ElementsAre(1, 3, 5));
  const FeatureMatrix queries = (FeatureMatrix(5, 2) << 0, 0, 4, 4.1, 8, -0.1, -1, 0, 9, 0).finished();
  EXPECT_THAT(model.predict(queries), ::testing::ElementsAre(1, 3, 5, 1, 5));
  EXPECT_EQ(all_decisions(model, queries)[0].size(), 3u); // 1 vs 3, 1 vs 5, 3 vs 5
  EXPECT_FALSE(model.has_probabilities());
}

TEST(LinearSvm, PredictionsAreTheOneVsOneVoteOfItsDecisionValues) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(40, features, labels, 9);
  for (Eigen::Index r = 0; r < features.rows(); r += 3) { // all five levels, overlapping
    labels[static_cast<std::size_t>(r)] = 1 + static_cast<int>(r % 5);
  }
  LinearSvmClassifier model("SVM-linear", {}, 1);
  model.fit(features, labels);
  ASSERT_EQ(model.classes().size(), 5u);
  const std::vector<int> predicted = model.predict(features);
  const auto decisions = all_decisions(model, features);
  std::set<int> seen;
  for (std::size_t r = 0; r < predicted.size(); ++r) {
    EXPECT_EQ(predicted[r], one_vs_one_vote(model.classes(), decisions[r]));
    seen.insert(predicted[r]);
  }
  EXPECT_GE(seen.size(), 3u);
}

TEST(LinearSvm, SameSeedSameModelAlsoWhenFittedConcurrently) {
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(60, features, labels, 5);
  for (Eigen::Index r = 0; r < features.rows(); r += 4) {
    labels[static_cast<std::size_t>(r)] = 1 + static_cast<int>(r % 5);
  }
  LinearSvmClassifier reference("SVM-linear", {}, 7), other_seed("SVM-linear", {}, 8);
  reference.fit(features, labels);
  other_seed.fit(features, labels);
  const auto expected = all_decisions(reference, features);
  // Both fits draw from rand() at once; the lock and the seed keep each one's draws its own.
  LinearSvmClassifier a("SVM-linear", {}, 7), b("SVM-linear", {}, 8);
  std::thread first([&] { a.fit(features, labels); });
  std::thread second([&] { b.fit(features, labels); });
  first.join();
  second.join();
  EXPECT_EQ(all_decisions(a, features), expected); // bit for bit
  EXPECT_EQ(all_decisions(b, features), all_decisions(other_seed, features));
}

TEST(LinearSvm, TheRegistryMakesItOnRequestAndRefusesProbabilities) {
  ClassifierSettings settings;
  EXPECT_EQ(make_classifier("SVM-linear", settings)->solver(), "libsvm C-SVC, one-vs-one"); // the default
  settings.linear_svm_solver = LinearSvmSolver::liblinear;
  const auto model = make_classifier("SVM-linear", settings);
  EXPECT_EQ(model->name(), "SVM-linear");
  EXPECT_EQ(model->solver(), "liblinear -s 3, one-vs-one");
  EXPECT_THAT(model->parameters_json(), ::testing::HasSubstr("L2R_L1LOSS_SVC_DUAL"));
  EXPECT_EQ(make_classifier("SVM-rbf", settings)->solver(), "libsvm C-SVC, one-vs-one"); // only SVM-linear
  settings.probabilities = true;
  EXPECT_THROW(make_classifier("SVM-linear", settings), UsageError);
  EXPECT_EQ(parse_linear_svm_solver("liblinear"), LinearSvmSolver::liblinear);
  EXPECT_EQ(parse_linear_svm_solver("libsvm"), LinearSvmSolver::libsvm);
  EXPECT_THROW(parse_linear_svm_solver("LIBLINEAR"), UsageError);
}

TEST(LinearSvm, SaveAndLoadGiveTheSameModel) {
  TempDir dir;
  FeatureMatrix features;
  std::vector<int> labels;
  triangle_clusters(15, features, labels, 8);
  labels[3] = 2;
  labels[20] = 4;
  ClassifierSettings settings;
  settings.linear_svm_solver = LinearSvmSolver::liblinear;
  settings.seed = 4;
  const auto model = make_classifier("SVM-linear", settings);
  model->fit(features, labels);
  const h5::Node file = h5::Node::create_file(dir / "model.h5");
  const h5::Node group = file.create_group("model");
  model->save(group);
  const auto loaded = load_classifier(group);
  EXPECT_EQ(loaded->solver(), "liblinear -s 3, one-vs-one");
  EXPECT_EQ(loaded->parameters_json(), model->parameters_json());
  const FeatureMatrix queries = (features.array() + 0.3).matrix();
  EXPECT_EQ(loaded->predict(queries), model->predict(queries));

  const h5::Node bad = file.create_group("bad"); // levels not ascending
  bad.set_attribute("name", "SVM-linear");
  bad.set_attribute("solver", "liblinear");
  bad.set_attribute("C", 1.0);
  bad.set_attribute("tolerance", 0.1);
  bad.set_attribute("bias", 1.0);
  bad.set_attribute("seed", std::int64_t{1});
  bad.write<std::int32_t>("labels", std::vector<std::int32_t>{3, 1});
  bad.write("weights", std::vector<double>{1, 2}, {1, 2});
  EXPECT_THROW(load_classifier(bad), InputError);
}

} // namespace
} // namespace hazsim
