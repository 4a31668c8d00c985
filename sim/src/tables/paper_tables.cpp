#include "hazsim/tables/paper_tables.hpp"

#include "hazsim/core/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vector>

#include <algorithm>
#include <array>
#include <cctype>

namespace hazsim {
namespace {

constexpr std::array<PaperMetrics, 16> kTableOne{{
    {"VGG-11", 43.6, 1.46, 67.3},
    {"VGG-13", 47.5, 1.24, 79.2},
    {"VGG-16", 46.5, 1.52, 71.3},
    {"ResNet-50", 39.6, 1.55, 68.3},
    {"ResNet-101", 45.5, 1.40, 75.2},
    {"ResNet-152", 42.6, 1.59, 70.3},
    {"DenseNet-121", 30.7, 1.78, 63.4},
    {"DenseNet-169", 38.6, 1.73, 65.3},
    {"DenseNet-201", 32.7, 1.76, 63.4},
    {"EfficientNet-b0", 44.6, 1.45, 72.3},
    {"EfficientNet-b1", 31.7, 1.85, 61.4},
    {"EfficientNet-b2", 34.7, 1.56, 68.3},
    {"EfficientNet-b3", 36.6, 1.58, 72.3},
    {"EfficientNet-b4", 47.5, 1.49, 72.3},
    {"EfficientNet-b5", 34.7, 1.70, 63.4},
    {"Randomized", 20.0, 2.0, 52.0},
}};

constexpr std::array<PaperMetrics, 9> kTableTwo{{
    {"1-NN", 27.2, 1.72, 64.5},
    {"3-NN", 28.8, 1.79, 61.0},
    {"5-NN", 30.8, 1.70, 66.3},
    {"11-NN", 32.4, 1.58, 68.4},
    {"LR", 36.9, 1.67, 67.1},
    {"SVM-linear", 37.1, 1.68, 66.8},
    {"SVM-poly", 37.1, 1.64, 68.5},
    {"SVM-rbf", 37.6, 1.63, 68.5},
    {"Randomized", 20.0, 2.0, 52.0},
}};

constexpr std::array<PaperMetrics, 7> kTableThree{{
    {"vision", 47.5, 1.24, 79.2},
    {"language", 37.6, 1.63, 68.5},
    {"VL-1", 46.5, 1.30, 78.2},
    {"VL-2", 47.5, 1.13, 84.2},
    {"VL-3", 44.6, 1.27, 80.2},
    {"VL-4", 47.5, 1.11, 83.2},
    {"VL-5", 48.5, 1.03, 83.2},
}};

std::string lower(std::string_view text) {
  std::string result(text);
  std::transform(result.begin(), result.end(), result.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return result;
}

// The paper writes "VGGNet-13" in Table I and "VGG-13" in the text.
std::string canonical_row_name(std::string_view name) {
  std::string result = lower(name);
  if (result.starts_with("vggnet-")) {
    result.erase(3, 3);
  }
  return result;
}

std::optional<PaperMetrics> find_row(std::span<const PaperMetrics> table, const std::string& key) {
  const auto row = std::find_if(table.begin(), table.end(),
                                [&](const PaperMetrics& candidate) { return canonical_row_name(candidate.name) == key; });
  if (row == table.end()) {
    return std::nullopt;
  }
  return *row;
}

} // namespace

std::span<const PaperMetrics> paper_table_one() { return kTableOne; }

std::optional<PaperMetrics> find_paper_table_one_row(std::string_view name) {
  return find_row(kTableOne, canonical_row_name(name));
}

PaperMetrics table_one_row(std::string_view name) {
  const std::optional<PaperMetrics> row = find_paper_table_one_row(name);
  if (!row) {
    throw UsageError(fmt::format("--like '{}' is not a row of the paper's Table I ({})", name, paper_table_one_names()));
  }
  return *row;
}

std::span<const PaperMetrics> paper_table_two() { return kTableTwo; }

std::optional<PaperMetrics> find_paper_table_two_row(std::string_view model) {
  const auto row = std::find_if(kTableTwo.begin(), kTableTwo.end(),
                                [&](const PaperMetrics& candidate) { return candidate.name == model; });
  return row == kTableTwo.end() ? std::nullopt : std::optional<PaperMetrics>(*row);
}

std::vector<std::string> table_one_row_names() {
  std::vector<std::string> names;
  for (const PaperMetrics& row : kTableOne) {
    if (row.name != "Randomized") {
      names.emplace_back(row.name);
    }
  }
  return names;
}

std::string paper_table_one_names() {
  std::vector<std::string_view> names;
  for (const PaperMetrics& row : kTableOne) {
    names.push_back(row.name);
  }
  return fmt::format("{}", fmt::join(names, ", "));
}

std::span<const PaperMetrics> paper_table_three() { return kTableThree; }

std::optional<PaperMetrics> find_paper_table_three_row(std::string_view modality) {
  return find_row(kTableThree, canonical_row_name(modality));
}

} // namespace hazsim
