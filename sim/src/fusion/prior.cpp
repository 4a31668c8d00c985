#include "hazsim/fusion/prior.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace hazsim {

std::string PriorSpec::name() const {
  switch (kind) {
  case PriorKind::uniform: return "uniform";
  case PriorKind::train_and_val: return "train+val";
  case PriorKind::test_mean: return "test-mean";
  case PriorKind::given: return fmt::format("[{:.17g}]", fmt::join(values, ", "));
  }
  return "?";
}

std::optional<PriorSpec> parse_named_prior(std::string_view text) {
  if (text == "uniform") {
    return PriorSpec{PriorKind::uniform, {}};
  }
  if (text == "train+val") {
    return PriorSpec{PriorKind::train_and_val, {}};
  }
  if (text == "test-mean") {
    return PriorSpec{PriorKind::test_mean, {}};
  }
  return std::nullopt;
}

std::optional<PriorSpec> prior_from_values(const DangerPmf& values) {
  double total = 0;
  for (double p : values) {
    if (!(p > 0) || !std::isfinite(p)) {
      return std::nullopt;
    }
    total += p;
  }
  PriorSpec prior{PriorKind::given, values};
  for (double& p : prior.values) {
    p /= total;
  }
  return prior;
}

std::optional<PriorSpec> parse_prior(std::string_view text) {
  if (auto named = parse_named_prior(text)) {
    return named;
  }
  DangerPmf values{};
  std::size_t level = 0, start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    double value = 0;
    const auto [end, error] = std::from_chars(text.data() + start, text.data() + comma, value);
    if (level == kDangerLevels || error != std::errc{} || end != text.data() + comma) {
      return std::nullopt;
    }
    values[level++] = value;
    start = comma + 1;
  }
  return level == kDangerLevels ? prior_from_values(values) : std::nullopt;
}

DangerPmf train_and_val_prior(const Dataset& dataset) {
  DangerPmf counts{};
  double total = 0;
  for (const Image& image : dataset.images()) {
    if (image.split != Split::test) {
      counts[static_cast<std::size_t>(image.mode - 1)] += 1;
      total += 1;
    }
  }
  for (double& c : counts) {
    c /= total;
  }
  return counts;
}

DangerPmf test_mean_prior(const Dataset& dataset) {
  DangerPmf mean{};
  double images = 0;
  for (const Image& image : dataset.images()) {
    if (image.split == Split::test) {
      const DangerPmf pmf = pmf_from_votes(image.votes);
      for (int d = 0; d < kDangerLevels; ++d) {
        mean[static_cast<std::size_t>(d)] += pmf[static_cast<std::size_t>(d)];
      }
      images += 1;
    }
  }
  for (double& p : mean) {
    p /= images;
  }
  return mean;
}

DangerPmf prior_pmf(const PriorSpec& prior, const Dataset& dataset) {
  switch (prior.kind) {
  case PriorKind::uniform: return DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2};
  case PriorKind::train_and_val: return train_and_val_prior(dataset);
  case PriorKind::test_mean: return test_mean_prior(dataset);
  case PriorKind::given: return prior.values;
  }
  return {};
}

} // namespace hazsim
