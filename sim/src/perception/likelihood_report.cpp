#include "hazsim/perception/likelihood_report.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace hazsim {

LikelihoodShape likelihood_shape(const LikelihoodMatrix& likelihood) {
  LikelihoodShape shape;
  for (int i = 1; i <= kDangerLevels; ++i) {
    int peak = 1;
    for (int d = 2; d <= kDangerLevels; ++d) {
      peak = likelihood(i, d) > likelihood(i, peak) ? d : peak;
    }
    shape.rows_peaking_on_diagonal += peak == i ? 1 : 0;
  }
  const double extremes = std::min(likelihood(1, 1), likelihood(5, 5));
  const double middle = std::max({likelihood(2, 2), likelihood(3, 3), likelihood(4, 4)});
  shape.extremes_highest = extremes > middle;
  return shape;
}

std::string likelihood_text(const LikelihoodMatrix& likelihood, std::string_view indent) {
  std::string text = fmt::format("{}{:>8}", indent, "y \\ D");
  for (int d = 1; d <= kDangerLevels; ++d) {
    text += fmt::format("{:>7}", d);
  }
  text += "\n";
  for (int i = 1; i <= kDangerLevels; ++i) {
    text += fmt::format("{}{:>8}", indent, i);
    for (int d = 1; d <= kDangerLevels; ++d) {
      text += fmt::format("{:7.3f}", likelihood(i, d));
    }
    text += "\n";
  }
  const LikelihoodShape shape = likelihood_shape(likelihood);
  text += fmt::format("{}rows whose largest entry is on the diagonal: {} of 5; diagonal highest at d = 1 and 5: {}\n",
                      indent, shape.rows_peaking_on_diagonal, shape.extremes_highest ? "yes" : "no");
  return text;
}

} // namespace hazsim
