#pragma once
//! \file paper_tables.hpp
//! The paper's published numbers that hazsim's outputs are compared with: Table I (visual danger
//! assessment of 15 CNNs and a randomized baseline, on the 101 test images) and Table III
//! (multi-modal fusion). Values are percentages for top-1 and off-by-1, levels for RMSE.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

//! One row of a published table.
struct PaperMetrics {
  std::string_view name;
  double top1_percent = 0;
  double rmse = 0;
  double off_by_one_percent = 0;
};

//! Table I, in the paper's order; names as hazsim spells them ("VGG-13", "EfficientNet-b4",
//! "Randomized").
std::span<const PaperMetrics> paper_table_one();

//! The Table I row called `name`: case-insensitive, and the paper's "VGGNet-13" is accepted for
//! "VGG-13". Nothing when there is no such row.
std::optional<PaperMetrics> find_paper_table_one_row(std::string_view name);

//! The names of Table I's network rows (without the randomized baseline), in the paper's order.
std::vector<std::string> table_one_row_names();
//! The names of Table I's rows, comma-separated (for help texts and error messages).
std::string paper_table_one_names();

//! Table III, keyed by hazsim's modality names: "vision", "language", "VL-1" … "VL-5".
std::span<const PaperMetrics> paper_table_three();

//! The Table III row for a modality; nothing for rows the paper does not have (VL-6 and above).
std::optional<PaperMetrics> find_paper_table_three_row(std::string_view modality);

} // namespace hazsim
