#pragma once
//! \file reliability_report.hpp
//! The reliability of ŝ (reliability.hpp) as the terminal shows it, as CSV (`reliability.csv`, one
//! row per modality and τ plus a pooled row per modality) and as a versioned HDF5 file
//! (`hazsim-reliability`, with the per-bin values the reliability diagram of
//! analysis/plot_reliability.py draws); both documented in docs/data-formats.md. Every form names
//! the vision source, so that numbers made with the surrogate CNN say so.

#include "hazsim/tables/reliability.hpp"
#include "hazsim/io/provenance.hpp"

#include "hazsim/io/table.hpp"
#include "hazsim/perception/cache_sources.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace hazsim {


//! The aligned table: per modality, Brier and ECE per τ and pooled, mean ŝ against mean o.
std::string reliability_text(const ReliabilityTable& table, const CacheSources& sources);

//! The table, declared once (io/table.hpp): one row per modality and τ, then one pooled over τ
//! per modality (`tau` "all"): modality, words, alpha, tau, n, brier, ece, mean_estimate,
//! mean_outcome, mean_true, vision_source.
ExportTable reliability_export(const ReliabilityTable& table, const CacheSources& sources);

//! reliability.csv: every column of reliability_export, every number exact.
std::string reliability_csv(const ReliabilityTable& table, const CacheSources& sources);

//! Its provenance: the inputs key changes exactly when the numbers would (caches' keys, settings,
//! the exponents).
Provenance reliability_provenance(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                  const std::string& vision_inputs_key, const std::string& language_inputs_key,
                                  const ReliabilitySettings& settings);

//! Writes the `hazsim-reliability` file atomically.
void save_reliability(const std::filesystem::path& path, const ReliabilityTable& table,
                      const CacheSources& sources, const Provenance& provenance);

//! Filetype and version of that file.
inline constexpr std::string_view kReliabilityFiletype = "hazsim-reliability";
//! Version 2: the caches read as CacheSources (perception/cache_sources.hpp).
inline constexpr std::int64_t kReliabilityVersion = 2;

} // namespace hazsim
