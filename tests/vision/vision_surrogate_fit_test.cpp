#include "hazsim/vision/vision_surrogate_fit.hpp"

#include "synthetic_data.hpp"

#include <gtest/gtest.h>

namespace hazsim {
namespace {

struct Images {
  std::vector<DangerVotes> votes;
  std::vector<int> truth;
  std::vector<std::uint64_t> index;
  SurrogateFitImages view() const { return {votes, truth, index}; }
};

Images synthetic_images(int scenes, int per_scene, double spread) {
  testing::SyntheticSpec spec;
  spec.train_scenes = scenes;
  spec.val_scenes = spec.test_scenes = 0;
  spec.images_per_scene = per_scene;
  spec.words_per_image = 0;
  spec.vote_spread = spread;
  const Dataset dataset = testing::synthetic_dataset(spec);
  Images images;
  for (std::size_t i = 0; i < dataset.images().size(); ++i) {
    images.votes.push_back(dataset.images()[i].votes);
    images.truth.push_back(dataset.images()[i].mode);
    images.index.push_back(i);
  }
  return images;
}

MetricTarget as_target(const DangerMetrics& metrics) { return {metrics.top1, metrics.rmse, metrics.off_by_one}; }

SurrogateParameters known(double noise, double lapse) {
  SurrogateParameters p;
  p.noise_sd = noise;
  p.lapse_rate = lapse;
  return p;
}

TEST(SurrogateFit, RecoversKnownParametersFromTheirExpectedMetrics) {
  const Images images = synthetic_images(20, 20, 1.0);
  for (const auto& truth : {known(0.6, 0.25), known(1.4, 0.05), known(0.3, 0.6)}) {
    const DangerMetrics expected = expected_surrogate_metrics(images.votes, images.truth, truth);
    const SurrogateFit fit = fit_surrogate(images.view(), as_target(expected), 1);
    EXPECT_NEAR(fit.parameters.noise_sd, truth.noise_sd, 1e-3 * truth.noise_sd);
    EXPECT_NEAR(fit.parameters.lapse_rate, truth.lapse_rate, 1e-3);
    EXPECT_LT(fit.misfit, 1e-8);
  }
}

TEST(SurrogateFit, RecoversKnownParametersFromASampledCnn) {
  // A "CNN" that is the surrogate with known parameters, observed through the metrics of one draw.
  const Images images = synthetic_images(50, 80, 1.0);
  const SurrogateParameters truth = known(0.8, 0.3);
  std::vector<int> predicted;
  for (std::size_t i = 0; i < images.votes.size(); ++i) {
    predicted.push_back(surrogate_output(images.votes[i], truth, 99, images.index[i]).level);
  }
  const DangerMetrics observed = danger_metrics(predicted, images.truth);
  const SurrogateFit fit = fit_surrogate(images.view(), as_target(observed), 1);
  EXPECT_NEAR(fit.parameters.noise_sd, truth.noise_sd, 0.15 * truth.noise_sd);
  EXPECT_NEAR(fit.parameters.lapse_rate, truth.lapse_rate, 0.06);
  EXPECT_NEAR(fit.expected.top1, observed.top1, 0.01);
  EXPECT_NEAR(fit.expected.rmse, observed.rmse, 0.02);
}

TEST(SurrogateFit, TemperatureMinimisesTheConfidenceKl) {
  const Images images = synthetic_images(10, 20, 1.0);
  const SurrogateFit fit = fit_surrogate(images.view(), {0.5, 1.2, 0.8}, 4);
  SurrogateParameters colder = fit.parameters, hotter = fit.parameters;
  colder.temperature /= 1.2;
  hotter.temperature *= 1.2;
  EXPECT_NEAR(mean_confidence_kl(images.view(), fit.parameters, 4), fit.mean_kl, 1e-12);
  EXPECT_LT(fit.mean_kl, mean_confidence_kl(images.view(), colder, 4));
  EXPECT_LT(fit.mean_kl, mean_confidence_kl(images.view(), hotter, 4));
}

TEST(SurrogateFit, IsDeterministic) {
  const Images images = synthetic_images(10, 20, 1.0);
  const SurrogateFit a = fit_surrogate(images.view(), {0.45, 1.3, 0.75}, 2);
  const SurrogateFit b = fit_surrogate(images.view(), {0.45, 1.3, 0.75}, 2);
  EXPECT_EQ(a.parameters.noise_sd, b.parameters.noise_sd);
  EXPECT_EQ(a.parameters.lapse_rate, b.parameters.lapse_rate);
  EXPECT_EQ(a.parameters.temperature, b.parameters.temperature);
}

TEST(SurrogateFit, RefusesMismatchedImages) {
  const std::vector<DangerVotes> votes{{1, 2, 3, 4, 5}};
  const std::vector<int> truth{};
  const std::vector<std::uint64_t> index{0};
  EXPECT_THROW(fit_surrogate({votes, truth, index}, {0.5, 1, 0.8}, 1), std::invalid_argument);
}

} // namespace
} // namespace hazsim
