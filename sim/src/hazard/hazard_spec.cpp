#include "hazsim/hazard/hazard_spec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim {

LinearSpreadParameters linear_spread_preset(HazardKind kind) {
  LinearSpreadParameters parameters; // smoke's, and the spread both kinds share
  if (kind == HazardKind::fire) {
    parameters.growth_mean = 0.2;
    parameters.growth_sd = 0.05;
  }
  return parameters;
}

std::string hazard_description(const HazardSpec& spec) {
  if (spec.is_static()) {
    return "static";
  }
  const LinearSpreadParameters& p = spec.building;
  std::string text = fmt::format("{} ({}): a step every {:g} s, growth ξ ~ N({:g}, {:g}²), spread λ ~ N({:g}, {:g}²)",
                                 kHazardModelWords.name(spec.model), kHazardKindWords.name(spec.kind), spec.step,
                                 p.growth_mean, p.growth_sd, p.spread_mean, p.spread_sd);
  if (p.initial) {
    text += fmt::format(", z(0) = {}", *p.initial);
  }
  if (!spec.segment_names.empty()) {
    text += fmt::format("; segments with their own parameters: {}", fmt::join(spec.segment_names, ", "));
  }
  return text;
}

} // namespace hazsim
