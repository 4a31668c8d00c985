#pragma once
//! \file metrics.hpp
//! The paper's three measures of a danger estimate against the ground truth D̃ (Section V-A):
//! top-1 accuracy, root mean squared error in levels, and off-by-1 accuracy (|ŷ − D̃| ≤ 1).

#include <cstddef>
#include <span>
#include <string_view>

namespace hazsim {

//! One row of a published table of the three metrics (the paper's Tables I–III, tables/paper_tables.hpp).
struct PaperMetrics {
  std::string_view name;
  double top1_percent = 0;
  double rmse = 0;
  double off_by_one_percent = 0;
};

struct DangerMetrics {
  std::size_t count = 0;
  double top1 = 0;       //!< fraction with ŷ = D̃
  double rmse = 0;       //!< sqrt(mean (ŷ − D̃)²)
  double off_by_one = 0; //!< fraction with |ŷ − D̃| ≤ 1
};

//! Metrics of paired predictions and truths (levels 1..5). Empty input gives count 0 and zeros;
//! spans of different lengths are a programming error (std::invalid_argument).
DangerMetrics danger_metrics(std::span<const int> predicted, std::span<const int> truth);

} // namespace hazsim
