#pragma once
//! \file language_table.hpp
//! Table II of the paper: every word classifier fitted on the training tuples (W, η) and evaluated
//! on the test tuples against their ratings η (top-1 %, RMSE, off-by-1 %), beside the paper's
//! published numbers.

#include "hazsim/language/language_data.hpp"
#include "hazsim/perception/metrics.hpp"
#include "hazsim/perception/paper_tables.hpp"

#include <span>
#include <string>
#include <vector>

namespace hazsim {

//! Table II as published, keyed like table_model_names() (the paper's "Logistic Regression" is
//! "LR", "SVM (RBF kernel)" is "SVM-rbf"), then the paper's "Randomized" baseline.
std::span<const PaperMetrics> paper_table_two();

//! One measured row.
struct LanguageTableRow {
  std::string model;
  DangerMetrics metrics;
  double seconds = 0; //!< wall time of this model's fit and prediction (models run concurrently)
};

//! Fits each of `models` (keys of table_model_names()) on the train tuples and evaluates it on the
//! test tuples; models run as parallel tasks. Rows come back in the order of `models`.
std::vector<LanguageTableRow> measure_language_table(const Dataset& dataset, const KeywordFeatures& features,
                                                     const LanguageTuples& tuples,
                                                     std::span<const std::string> models,
                                                     const ClassifierSettings& settings);

//! `model,top1,rmse,off_by_1` with top-1 and off-by-1 in percent.
std::string language_table_csv(std::span<const LanguageTableRow> rows);
//! A Markdown table with the paper's numbers beside ours.
std::string language_table_markdown(std::span<const LanguageTableRow> rows);
//! Aligned text for the terminal, the paper's numbers beside ours.
std::string language_table_text(std::span<const LanguageTableRow> rows);

} // namespace hazsim
