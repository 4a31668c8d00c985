#pragma once
//! \file fusion_table_report.hpp
//! The fusion table (fusion_table.hpp) as the terminal shows it and as CSV and Markdown, and the
//! provenance that keys it (its HDF5 file is fusion_table_file.hpp). Every form names the vision
//! source, so that a table made with the surrogate CNN says so.

#include "hazsim/tables/fusion_table.hpp"
#include "hazsim/io/provenance.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include "hazsim/io/table.hpp"
#include "hazsim/perception/cache_sources.hpp"

#include <filesystem>
#include <string>

namespace hazsim {

//! The table, declared once (io/table.hpp): per row the modality, the words and α, the mean and
//! sd of the three metrics over the repeats (top-1 and off-by-1 in percent, RMSE in levels), the
//! paper's Table III numbers (NULL where the paper has no such row), the images short of words
//! (NULL for vision), and the vision source.
ExportTable fusion_table_export(const FusionTable& table, const CacheSources& sources);

//! The aligned table with the paper's Table III beside it, under its caption.
std::string fusion_table_text(const FusionTable& table, const CacheSources& sources);

//! fusion_table.csv: every column of fusion_table_export, every number exact.
std::string fusion_table_csv(const FusionTable& table, const CacheSources& sources);

//! A Markdown copy of the text table.
std::string fusion_table_markdown(const FusionTable& table, const CacheSources& sources);

//! The provenance of a table measured from these caches with these settings: its inputs key
//! changes exactly when the table would (caches' keys, repeats, seed, words, prior, floor, and
//! the tempering exponents when there are VLt rows).
Provenance fusion_table_provenance(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language,
                                   const FusionTableSettings& settings);


} // namespace hazsim
