#include "fusion_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/fusion/fusion.hpp"

#include <fmt/format.h>

namespace hazsim::cli {
namespace {

std::string prior_choices(TestMeanPrior test_mean) {
  return test_mean == TestMeanPrior::allowed ? "'uniform', 'test-mean', 'train+val' or five positive numbers p1,…,p5"
                                             : "'uniform', 'train+val' or five positive numbers p1,…,p5";
}

} // namespace

void add_fusion_input_options(CLI::App& command, FusionInputOptions& options, TestMeanPrior test_mean,
                              const std::string& prior_help) {
  options.floor = FusionSettings{}.likelihood_floor;
  command.add_option("--prior", options.prior, fmt::format("p(d): {} (normalised); {}", prior_choices(test_mean), prior_help))
      ->capture_default_str();
  command.add_option("--floor", options.floor, "likelihood floor: entries below it are raised to it")
      ->check(CLI::Range(1e-300, 0.999999))
      ->capture_default_str();
  command.add_option("--vision", options.vision, "vision cache (default: <results>/perception/vision_cache.h5)");
  command.add_option("--language", options.language, "language cache (default: <results>/perception/language_cache.h5)");
  command.add_option("--dataset", options.dataset, "dataset file (default: dataset.h5 in the cache)");
}

PriorSpec fusion_prior(const FusionInputOptions& options, TestMeanPrior test_mean) {
  const auto prior = parse_prior(options.prior);
  if (!prior || (prior->kind == PriorKind::test_mean && test_mean == TestMeanPrior::refused)) {
    throw UsageError(fmt::format("--prior '{}': expected {}", options.prior, prior_choices(test_mean)));
  }
  return *prior;
}

} // namespace hazsim::cli
