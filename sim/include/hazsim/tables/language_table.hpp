#pragma once
//! \file language_table.hpp
//! Table II of the paper: every word classifier fitted on the training tuples (W, η) and evaluated
//! on the test tuples against their ratings η (top-1 %, RMSE, off-by-1 %), beside the paper's
//! published numbers. Fitting the eight models takes minutes, so the measured table is kept
//! (language_table_file.hpp) with the key of its inputs and measured again only when that key
//! changes: measure_or_reuse_language_table makes that decision.

#include "hazsim/io/derived_file.hpp"
#include "hazsim/io/provenance.hpp"
#include "hazsim/io/table.hpp"
#include "hazsim/language/language_data.hpp"
#include "hazsim/perception/metrics.hpp"
#include "hazsim/tables/paper_tables.hpp"

#include <array>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace hazsim {

//! Table II as published, keyed like table_model_names() (the paper's "Logistic Regression" is
//! "LR", "SVM (RBF kernel)" is "SVM-rbf"), then the paper's "Randomized" baseline.

//! One measured row.
struct LanguageTableRow {
  std::string model;
  DangerMetrics metrics;
  double seconds = 0; //!< wall time of this model's fit and prediction (models run concurrently)
  std::string solver; //!< the library and method that fit it (Classifier::solver)
};

//! Who solves Table II's SVM-linear row unless asked otherwise: liblinear's -s 3 one-vs-one
//! reproduces libsvm's row within 0.3 points in a fraction of the time (docs/data-formats.md).
inline constexpr LinearSvmSolver kTableLinearSvmSolver = LinearSvmSolver::liblinear;

//! Fits each of `models` (keys of table_model_names()) on the train tuples and evaluates it on the
//! test tuples; models run as parallel tasks. Rows come back in the order of `models`. SVM-linear is
//! solved by `settings.linear_svm_solver`.
std::vector<LanguageTableRow> measure_language_table(const Dataset& dataset, const KeywordFeatures& features,
                                                     const LanguageTuples& tuples,
                                                     std::span<const std::string> models,
                                                     const ClassifierSettings& settings);

//! Table II with what it was measured on: the rows, the tuple counts per split and the inputs.
struct LanguageTable {
  std::vector<LanguageTableRow> rows;
  std::array<LanguageSplitCounts, kSplitCount> counts{}; //!< the training tuples per split
  //! inputs_key = language_table_inputs_key(…); the dataset's and the word vectors' hashes.
  Provenance provenance;
  //! The canonical JSON the inputs key hashes (recorded so that a key can be explained).
  std::string inputs;
};

//! The canonical JSON of everything that determines Table II: the layout, hazsim's version and the
//! language code's revision, the dataset's and the word vectors' hashes, every model with its
//! parameters, and the classifier settings that change results (the seed; not the speed-only SVM
//! kernel cache; the SVM-linear solver), with libsvm's and liblinear's versions.
std::string language_table_inputs(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                  std::span<const std::string> models, const ClassifierSettings& settings);
//! Its SHA-256: equal keys mean equal tables.
std::string language_table_inputs_key(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                      std::span<const std::string> models, const ClassifierSettings& settings);

//! language_table.h5, .csv and .md in `directory`.
struct LanguageTableFiles {
  std::filesystem::path file, csv, markdown;
};
LanguageTableFiles language_table_files(const std::filesystem::path& directory);

//! Table II for these inputs in `directory` (io/derived_file.hpp): reused when `language_table.h5`
//! there records the same inputs key (and `force` is false), else measured from the store (loaded
//! only then) and saved atomically. Either way `language_table.csv` and `.md` are (re)written from
//! it. A file that cannot be read is measured again, as any stale one is.
Derived<LanguageTable> reuse_or_build_language_table(const Dataset& dataset, const std::filesystem::path& store_file,
                                                     std::span<const std::string> models,
                                                     const ClassifierSettings& settings,
                                                     const std::filesystem::path& directory, bool force);

//! Table II, declared once (io/table.hpp): per model its top-1 and off-by-1 in percent and RMSE in
//! levels, the paper's numbers beside them (NULL for a model the paper does not have), the solver.
ExportTable language_table_export(std::span<const LanguageTableRow> rows);

//! language_table.csv: every column of language_table_export, every number exact.
std::string language_table_csv(std::span<const LanguageTableRow> rows);
//! Its Markdown form: the paper's numbers beside ours and each row's solver.
std::string language_table_markdown(std::span<const LanguageTableRow> rows);
//! Its aligned text for the terminal.
std::string language_table_text(std::span<const LanguageTableRow> rows);

} // namespace hazsim
