#pragma once
//! \file paper_tables.hpp
//! The paper's published numbers that hazsim's outputs are compared with: Table I (visual danger
//! assessment of 15 CNNs and a randomized baseline, on the 101 test images), Table II (language
//! perception: 8 classifiers and a randomized baseline, on the test keyword tuples) and Table III
//! (multi-modal fusion). Values are percentages for top-1 and off-by-1, levels for RMSE.

#include "hazsim/perception/metrics.hpp"

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {


//! Table I, in the paper's order; names as hazsim spells them ("VGG-13", "EfficientNet-b4",
//! "Randomized").
std::span<const PaperMetrics> paper_table_one();

//! The Table I row called `name`: case-insensitive, and the paper's "VGGNet-13" is accepted for
//! "VGG-13". Nothing when there is no such row.
std::optional<PaperMetrics> find_paper_table_one_row(std::string_view name);
//! The same, or UsageError naming the rows (for `--like`).
PaperMetrics table_one_row(std::string_view name);

//! The names of Table I's network rows (without the randomized baseline), in the paper's order.
std::vector<std::string> table_one_row_names();
//! The names of Table I's rows, comma-separated (for help texts and error messages).
std::string paper_table_one_names();

//! Table II (language perception, on the test keyword tuples), keyed by hazsim's model names
//! ("1-NN" … "SVM-rbf", "Randomized").
std::span<const PaperMetrics> paper_table_two();
//! The Table II row of a model (exact name); nothing for a model the paper does not have.
std::optional<PaperMetrics> find_paper_table_two_row(std::string_view model);

//! Table III, keyed by hazsim's modality names: "vision", "language", "VL-1" … "VL-5".
std::span<const PaperMetrics> paper_table_three();

//! The Table III row for a modality; nothing for rows the paper does not have (VL-6 and above).
std::optional<PaperMetrics> find_paper_table_three_row(std::string_view modality);

} // namespace hazsim
