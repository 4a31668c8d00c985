#include "hazsim/fusion/fusion_settings_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace hazsim {

void write_fusion_settings(const h5::Node& node, const FusionSettings& settings) {
  node.set_attribute("likelihood_floor", settings.likelihood_floor);
  node.write("prior", std::vector<double>(settings.prior.begin(), settings.prior.end()));
}

FusionSettings read_fusion_settings(const h5::Node& node) {
  FusionSettings settings;
  settings.likelihood_floor = node.double_attribute("likelihood_floor");
  if (!(settings.likelihood_floor > 0 && settings.likelihood_floor < 1)) {
    node.fail("likelihood_floor", "is not in (0, 1)");
  }
  const auto prior = node.read_shaped<double>("prior", {kDangerLevels});
  double total = 0;
  for (std::size_t d = 0; d < prior.size(); ++d) {
    if (!std::isfinite(prior[d]) || prior[d] <= 0) {
      node.fail("prior", fmt::format("p({}) is not a positive number", d + 1));
    }
    settings.prior[d] = prior[d];
    total += prior[d];
  }
  if (std::abs(total - 1) > 1e-9) {
    node.fail("prior", "does not sum to 1");
  }
  return settings;
}

} // namespace hazsim
