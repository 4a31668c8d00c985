// libsvm's one-vs-one vote (one_vs_one_vote.hpp): who gets each pair's vote, ties to the first
// class, and agreement with libsvm's own prediction on fitted models.

#include "hazsim/language/one_vs_one_vote.hpp"

#include "hazsim/language/svm_classifier.hpp"

#include "language_test_data.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace hazsim {
namespace {

TEST(OneVsOneVote, EachPairVotesForItsFirstClassOnlyWhenPositive) {
  const std::vector<int> two{2, 4};
  EXPECT_EQ(one_vs_one_vote(two, std::vector<double>{0.5}), 2);
  EXPECT_EQ(one_vs_one_vote(two, std::vector<double>{-0.5}), 4);
  EXPECT_EQ(one_vs_one_vote(two, std::vector<double>{0.0}), 4); // exactly 0: libsvm's "else" branch
  // Pairs (1,3) (1,5) (3,5): 3 beats 1 and 5.
  EXPECT_EQ(one_vs_one_vote(std::vector<int>{1, 3, 5}, std::vector<double>{-1, 1, 1}), 3);
}

TEST(OneVsOneVote, TiesGoToTheFirstTiedClass) {
  // A cycle: 1 beats 2, 2 beats 3, 3 beats 1: one vote each, the first class wins.
  EXPECT_EQ(one_vs_one_vote(std::vector<int>{1, 2, 3}, std::vector<double>{1, -1, 1}), 1);
  // Five levels, pairs in libsvm's order (1,2) (1,3) (1,4) (1,5) (2,3) (2,4) (2,5) (3,4) (3,5) (4,5).
  const std::vector<int> levels{1, 2, 3, 4, 5};
  // Votes 0, 2, 3, 3, 2: levels 3 and 4 tie, the lower wins.
  EXPECT_EQ(one_vs_one_vote(levels, std::vector<double>{-1, -1, -1, -1, 1, -1, -1, 1, 1, 1}), 3);
  // Level i beats i + 1 and i + 2 (mod 5): two votes each, a five-way tie that level 1 wins.
  EXPECT_EQ(one_vs_one_vote(levels, std::vector<double>{1, 1, -1, -1, 1, 1, -1, 1, 1, 1}), 1);
  // The same cycle over levels 2, 3, 4: the first class, not index 0's level 1.
  EXPECT_EQ(one_vs_one_vote(std::vector<int>{2, 3, 4}, std::vector<double>{1, -1, 1}), 2);
}

TEST(OneVsOneVote, RefusesMismatchedSizes) {
  EXPECT_THROW(one_vs_one_vote(std::vector<int>{1}, std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(one_vs_one_vote(std::vector<int>{1, 2, 3}, std::vector<double>{1, 1}), std::invalid_argument);
}

TEST(OneVsOneVote, AgreesWithLibsvmsOwnPrediction) {
  FeatureMatrix features;
  std::vector<int> labels;
  testing::triangle_clusters(40, features, labels, 9);
  for (Eigen::Index r = 0; r < features.rows(); r += 3) {
    labels[static_cast<std::size_t>(r)] = 1 + static_cast<int>(r % 5);
  }
  SvmClassifier model("SVM-rbf", {}, {});
  model.fit(features, labels);
  const std::vector<int> predicted = model.predict(features);
  const std::vector<int> classes{1, 2, 3, 4, 5};
  for (Eigen::Index r = 0; r < features.rows(); ++r) {
    const std::span<const double> x(features.data() + r * features.cols(), 2);
    EXPECT_EQ(one_vs_one_vote(classes, model.decision_values(x)), predicted[static_cast<std::size_t>(r)]);
  }
}

} // namespace
} // namespace hazsim
