#include "hazsim/perception/metrics.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace hazsim {

DangerMetrics danger_metrics(std::span<const int> predicted, std::span<const int> truth) {
  if (predicted.size() != truth.size()) {
    throw std::invalid_argument("danger_metrics: predictions and truths differ in length");
  }
  DangerMetrics metrics;
  metrics.count = predicted.size();
  if (metrics.count == 0) {
    return metrics;
  }
  std::size_t exact = 0, near = 0;
  long long squared = 0; // integer sums keep the result independent of summation order
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    const int error = predicted[i] - truth[i];
    exact += error == 0 ? 1 : 0;
    near += std::abs(error) <= 1 ? 1 : 0;
    squared += static_cast<long long>(error) * error;
  }
  const auto n = static_cast<double>(metrics.count);
  metrics.top1 = static_cast<double>(exact) / n;
  metrics.off_by_one = static_cast<double>(near) / n;
  metrics.rmse = std::sqrt(static_cast<double>(squared) / n);
  return metrics;
}

} // namespace hazsim
