#pragma once
//! \file fusion_table_build.hpp
//! Table III kept up to date: measured from the two caches, or — when `fusion_table.h5` in the
//! output directory records the inputs key the request would record (fusion_table_provenance:
//! both caches' keys, repeats, seed, words, prior, floor) — read back and reused, so that running
//! `hazsim perceive fusion --table` again with nothing changed prints the same table without
//! redrawing the words. Either way the CSV and Markdown copies are (re)written from the table.

#include "hazsim/tables/fusion_table_file.hpp"

#include <filesystem>

namespace hazsim {

//! Table III measured, or found up to date.
struct FusionTableBuild {
  StoredFusionTable stored;
  bool rebuilt = false; //!< false when the file in the directory recorded the same inputs key
  std::filesystem::path file, csv, markdown; //!< fusion_table.h5, .csv and .md in the directory
};

//! Table III for these caches and settings in `directory` (see above); `force` measures it even
//! when it is up to date. A file there that cannot be read is measured again, as any stale cache
//! is. Throws what compute_fusion_table and fusion_table_inputs throw.
FusionTableBuild measure_or_reuse_fusion_table(const Dataset& dataset, const VisionCache& vision,
                                               const LanguageCache& language, const FusionTableSettings& settings,
                                               const FusionTableSources& sources,
                                               const std::filesystem::path& directory, bool force);

} // namespace hazsim
