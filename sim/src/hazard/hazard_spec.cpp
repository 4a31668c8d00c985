#include "hazsim/hazard/hazard_spec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

namespace hazsim {

LinearSpreadParameters linear_spread_preset(HazardKind kind) {
  LinearSpreadParameters parameters; // smoke's, and the spread both kinds share
  if (kind == HazardKind::fire) {
    parameters.growth_mean = 0.2;
    parameters.growth_sd = 0.05;
  }
  return parameters;
}

double SpreadDelayParameters::mean_delay(SpreadDelay delay, double length) const {
  switch (delay) {
  case SpreadDelay::exponential: return 1 / rate;
  case SpreadDelay::lognormal: return median * std::exp(sigma * sigma / 2);
  case SpreadDelay::speed: return length / speed;
  }
  return 0;
}

namespace {

std::string ignition_description(const HazardSpec& spec) {
  const IgnitionSpreadSpec& ignition = spec.ignition;
  const SpreadDelayParameters& p = ignition.building;
  std::string text = ignition.ignition_segment
                         ? fmt::format("{} ignition{} drawn per run in segment {}", ignition.ignition_count,
                                       ignition.ignition_count == 1 ? "" : "s", ignition.ignition_segment_name)
                         : fmt::format("{} listed ignition{}", ignition.ignitions.size(),
                                       ignition.ignitions.size() == 1 ? "" : "s");
  switch (ignition.delay) {
  case SpreadDelay::exponential: text += fmt::format(", exponential delays (rate {:g} /s)", p.rate); break;
  case SpreadDelay::lognormal:
    text += fmt::format(", lognormal delays (median {:g} s, sigma {:g})", p.median, p.sigma);
    break;
  case SpreadDelay::speed: text += fmt::format(", delays of length ÷ {:g} m/s", p.speed); break;
  }
  std::string stages;
  for (const auto& [since, level] : ignition.stages) {
    stages += fmt::format("{}{:g} s: {}", stages.empty() ? "" : ", ", since, level);
  }
  return fmt::format("ignition-spread: {}, stages [{}]", text, stages);
}

} // namespace

std::string closure_description(const ClosureSpec& closure) {
  const std::string when = closure.at ? fmt::format("at {:g} s", *closure.at) : fmt::format("at level {}", *closure.level);
  return fmt::format("{} {}{}", closure.name, when, closure.told ? " (told)" : "");
}

namespace {

std::string levels_description(const HazardSpec& spec) {
  if (spec.is_static()) {
    return "static";
  }
  std::string segments;
  if (!spec.segment_names.empty()) {
    segments = fmt::format("; segments with their own parameters: {}", fmt::join(spec.segment_names, ", "));
  }
  if (spec.model == HazardModel::ignition_spread) {
    return ignition_description(spec) + segments;
  }
  const LinearSpreadParameters& p = spec.building;
  std::string text = fmt::format("{} ({}): a step every {:g} s, growth ξ ~ N({:g}, {:g}²), spread λ ~ N({:g}, {:g}²)",
                                 kHazardModelWords.name(spec.model), kHazardKindWords.name(spec.kind), spec.step,
                                 p.growth_mean, p.growth_sd, p.spread_mean, p.spread_sd);
  if (p.initial) {
    text += fmt::format(", z(0) = {}", *p.initial);
  }
  return text + segments;
}

} // namespace

std::string hazard_description(const HazardSpec& spec) {
  std::string text = levels_description(spec);
  if (spec.has_closures()) {
    std::vector<std::string> closures;
    for (const ClosureSpec& closure : spec.closures) {
      closures.push_back(closure_description(closure));
    }
    text += fmt::format("; closures: {}", fmt::join(closures, ", "));
  }
  if (spec.known && !spec.is_static()) {
    text += "; the team knows the model";
  }
  return text;
}

} // namespace hazsim
