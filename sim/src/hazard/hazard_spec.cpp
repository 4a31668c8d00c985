#include "hazsim/hazard/hazard_spec.hpp"

namespace hazsim {

LinearSpreadParameters linear_spread_preset(HazardKind kind) {
  LinearSpreadParameters parameters; // smoke's, and the spread both kinds share
  if (kind == HazardKind::fire) {
    parameters.growth_mean = 0.2;
    parameters.growth_sd = 0.05;
  }
  return parameters;
}

} // namespace hazsim
