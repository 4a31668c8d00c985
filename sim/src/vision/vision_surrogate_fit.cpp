#include "hazsim/vision/vision_surrogate_fit.hpp"

#include <Eigen/Core>
#include <boost/math/tools/minima.hpp>
#include <unsupported/Eigen/NonLinearOptimization>
#include <unsupported/Eigen/NumericalDiff>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

namespace hazsim {
namespace {

constexpr int kQuadraturePoints = 32; // error below 3e-9 on every image of the dataset
// One standard error of each metric on 101 test images, roughly (see the header).
constexpr double kTop1Scale = 0.05, kRmseScale = 0.10, kOffByOneScale = 0.05;
// The grid that finds the basin of the least-squares fit.
constexpr double kSmallestNoise = 0.02, kLargestNoise = 20.0;
constexpr int kNoiseSteps = 40, kLapseSteps = 100;
// Brent's search interval for T, on a log scale.
constexpr double kSmallestTemperature = 1e-2, kLargestTemperature = 1e4;

// Per-image means of the three quantities behind the metrics; the lapse part mixes in linearly.
struct MetricMeans {
  double exact = 0;   // P(y = D̃)
  double squared = 0; // E (y − D̃)²
  double near = 0;    // P(|y − D̃| ≤ 1)
};

void check_images(std::span<const DangerVotes> votes, std::span<const int> truth) {
  if (votes.empty() || votes.size() != truth.size()) {
    throw std::invalid_argument("surrogate fit: need equally many votes and truths, at least one");
  }
}

// Images that share votes and truth share their expected metrics: each distinct pair is
// integrated once and weighted by its share of the images (the real data has 594 distinct vote
// vectors among 1002 images). Sorted, so the sums run in a fixed order.
struct DistinctImages {
  std::vector<DangerVotes> votes;
  std::vector<int> truth;
  std::vector<double> weight; // share of the images, summing to 1
};

DistinctImages distinct_images(std::span<const DangerVotes> votes, std::span<const int> truth) {
  std::map<std::pair<DangerVotes, int>, std::size_t> counts;
  for (std::size_t i = 0; i < votes.size(); ++i) {
    ++counts[{votes[i], truth[i]}];
  }
  DistinctImages distinct;
  for (const auto& [key, count] : counts) {
    distinct.votes.push_back(key.first);
    distinct.truth.push_back(key.second);
    distinct.weight.push_back(static_cast<double>(count) / static_cast<double>(votes.size()));
  }
  return distinct;
}

MetricMeans means_of(const std::vector<DangerPmf>& distributions, const DistinctImages& images) {
  MetricMeans means;
  for (std::size_t i = 0; i < distributions.size(); ++i) { // fixed order: reproducible sums
    for (int level = 1; level <= kDangerLevels; ++level) {
      const double p = images.weight[i] * distributions[i][static_cast<std::size_t>(level - 1)];
      const int error = level - images.truth[i];
      means.exact += error == 0 ? p : 0;
      means.near += std::abs(error) <= 1 ? p : 0;
      means.squared += p * error * error;
    }
  }
  return means;
}

// The metrics of a network that reads every image (ρ = 0) with noise σ.
MetricMeans reading_means(const DistinctImages& images, double noise_sd, double smoothing,
                          const GaussHermiteRule& rule) {
  SurrogateParameters reading;
  reading.noise_sd = noise_sd;
  reading.smoothing = smoothing;
  // Serial on purpose: one evaluation is a few milliseconds, too little to pay for a parallel
  // region on a busy machine (measured ten times slower with two contended threads).
  std::vector<DangerPmf> distributions(images.votes.size());
  for (std::size_t i = 0; i < images.votes.size(); ++i) {
    distributions[i] = surrogate_level_distribution(images.votes[i], reading, rule);
  }
  return means_of(distributions, images);
}

// The metrics of a lapse: y uniform on 1..5.
MetricMeans lapse_means(const DistinctImages& images) {
  const std::vector<DangerPmf> uniform(images.votes.size(), DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2});
  return means_of(uniform, images);
}

DangerMetrics mix(const MetricMeans& reading, const MetricMeans& lapse, double lapse_rate, std::size_t count) {
  auto blend = [&](double a, double b) { return (1 - lapse_rate) * a + lapse_rate * b; };
  DangerMetrics metrics;
  metrics.count = count;
  metrics.top1 = blend(reading.exact, lapse.exact);
  metrics.rmse = std::sqrt(blend(reading.squared, lapse.squared));
  metrics.off_by_one = blend(reading.near, lapse.near);
  return metrics;
}

struct FitContext {
  DistinctImages images;
  MetricTarget target;
  double smoothing;
  GaussHermiteRule rule;
  MetricMeans lapse;
  std::size_t count; // images, with repetitions
};

// x = (log σ, u) with ρ = sin² u.
SurrogateParameters parameters_at(double log_noise, double u, double smoothing) {
  SurrogateParameters parameters;
  parameters.noise_sd = std::exp(log_noise);
  parameters.lapse_rate = std::sin(u) * std::sin(u);
  parameters.smoothing = smoothing;
  return parameters;
}

DangerMetrics expected_at(const FitContext& context, const SurrogateParameters& parameters) {
  const MetricMeans reading = reading_means(context.images, parameters.noise_sd, context.smoothing, context.rule);
  return mix(reading, context.lapse, parameters.lapse_rate, context.count);
}

// Eigen's MINPACK port wants a functor with these names.
struct ScaledResiduals {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  const FitContext* context = nullptr;

  int inputs() const { return 2; }
  int values() const { return 3; }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& residuals) const {
    const DangerMetrics metrics = expected_at(*context, parameters_at(x[0], x[1], context->smoothing));
    residuals.resize(3);
    residuals[0] = (metrics.top1 - context->target.top1) / kTop1Scale;
    residuals[1] = (metrics.rmse - context->target.rmse) / kRmseScale;
    residuals[2] = (metrics.off_by_one - context->target.off_by_one) / kOffByOneScale;
    return 0;
  }
};

// The best point of a (log σ, ρ) grid: ρ mixes in linearly, so one quadrature per σ suffices.
SurrogateParameters grid_start(const FitContext& context) {
  SurrogateParameters best;
  double best_misfit = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kNoiseSteps; ++s) {
    const double noise_sd =
        kSmallestNoise * std::pow(kLargestNoise / kSmallestNoise, static_cast<double>(s) / (kNoiseSteps - 1));
    const MetricMeans reading = reading_means(context.images, noise_sd, context.smoothing, context.rule);
    for (int r = 0; r <= kLapseSteps; ++r) {
      const double lapse_rate = static_cast<double>(r) / kLapseSteps;
      const double misfit = metric_misfit(mix(reading, context.lapse, lapse_rate, 0), context.target);
      if (misfit < best_misfit) {
        best_misfit = misfit;
        best.noise_sd = noise_sd;
        best.lapse_rate = lapse_rate;
      }
    }
  }
  best.smoothing = context.smoothing;
  return best;
}

SurrogateParameters polish(const FitContext& context, const SurrogateParameters& start) {
  Eigen::VectorXd x(2);
  x << std::log(start.noise_sd), std::asin(std::sqrt(start.lapse_rate));
  ScaledResiduals residuals;
  residuals.context = &context;
  Eigen::NumericalDiff<ScaledResiduals, Eigen::Central> differentiated(residuals);
  Eigen::LevenbergMarquardt<Eigen::NumericalDiff<ScaledResiduals, Eigen::Central>> solver(differentiated);
  solver.parameters.xtol = 1e-10;
  solver.parameters.ftol = 1e-12;
  solver.parameters.maxfev = 300;
  solver.minimize(x);
  SurrogateParameters polished = parameters_at(x[0], x[1], context.smoothing);
  // LM only ever accepts steps that lower the objective, but guard the grid's answer anyway.
  if (!std::isfinite(polished.noise_sd) ||
      metric_misfit(expected_at(context, polished), context.target) >
          metric_misfit(expected_at(context, start), context.target)) {
    return start;
  }
  return polished;
}

struct RealisedLogits {
  std::vector<std::array<double, kDangerLevels>> logits;
  std::vector<DangerPmf> votes_pmf;
};

RealisedLogits realise(const SurrogateFitImages& images, const SurrogateParameters& parameters, std::uint64_t seed) {
  RealisedLogits realised;
  for (std::size_t i = 0; i < images.votes.size(); ++i) {
    bool lapsed = false;
    realised.logits.push_back(surrogate_logits(images.votes[i], parameters, seed, images.image[i], lapsed));
    realised.votes_pmf.push_back(pmf_from_votes(images.votes[i]));
  }
  return realised;
}

double mean_kl(const RealisedLogits& realised, double temperature) {
  double total = 0;
  for (std::size_t i = 0; i < realised.logits.size(); ++i) {
    const DangerPmf confidence = surrogate_confidence(realised.logits[i], temperature);
    for (std::size_t d = 0; d < confidence.size(); ++d) {
      const double p = realised.votes_pmf[i][d];
      if (p > 0) { // 0 · log 0 = 0
        total += p * (std::log(p) - std::log(confidence[d]));
      }
    }
  }
  return total / static_cast<double>(realised.logits.size());
}

} // namespace

DangerMetrics expected_surrogate_metrics(std::span<const DangerVotes> votes, std::span<const int> truth,
                                         const SurrogateParameters& parameters) {
  check_images(votes, truth);
  parameters.validate();
  const GaussHermiteRule rule = GaussHermiteRule::with_points(kQuadraturePoints);
  const DistinctImages images = distinct_images(votes, truth);
  return mix(reading_means(images, parameters.noise_sd, parameters.smoothing, rule), lapse_means(images),
             parameters.lapse_rate, votes.size());
}

double metric_misfit(const DangerMetrics& expected, const MetricTarget& target) {
  const double top1 = (expected.top1 - target.top1) / kTop1Scale;
  const double rmse = (expected.rmse - target.rmse) / kRmseScale;
  const double near = (expected.off_by_one - target.off_by_one) / kOffByOneScale;
  return top1 * top1 + rmse * rmse + near * near;
}

double mean_confidence_kl(const SurrogateFitImages& images, const SurrogateParameters& parameters, std::uint64_t seed) {
  return mean_kl(realise(images, parameters, seed), parameters.temperature);
}

SurrogateFit fit_surrogate(const SurrogateFitImages& images, const MetricTarget& target, std::uint64_t seed,
                           double smoothing) {
  check_images(images.votes, images.truth);
  if (images.image.size() != images.votes.size()) {
    throw std::invalid_argument("surrogate fit: need an image index per image");
  }
  const DistinctImages distinct = distinct_images(images.votes, images.truth);
  const FitContext context{distinct, target, smoothing, GaussHermiteRule::with_points(kQuadraturePoints),
                           lapse_means(distinct), images.votes.size()};
  SurrogateFit fit;
  fit.parameters = polish(context, grid_start(context));
  fit.expected = expected_at(context, fit.parameters);
  fit.misfit = metric_misfit(fit.expected, target);

  const RealisedLogits realised = realise(images, fit.parameters, seed);
  const auto [log_temperature, kl] = boost::math::tools::brent_find_minima(
      [&](double log_t) { return mean_kl(realised, std::exp(log_t)); }, std::log(kSmallestTemperature),
      std::log(kLargestTemperature), 40);
  fit.parameters.temperature = std::exp(log_temperature);
  fit.mean_kl = kl;
  return fit;
}

} // namespace hazsim
