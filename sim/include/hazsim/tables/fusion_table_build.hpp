#pragma once
//! \file fusion_table_build.hpp
//! Table III kept up to date (io/derived_file.hpp): measured from the two caches, or — when
//! `fusion_table.h5` in the output directory records the inputs key the request would record
//! (fusion_table_provenance: both caches' keys, repeats, seed, words, prior, floor) — read back and
//! reused, so that running `hazsim perceive fusion --table` again with nothing changed prints the
//! same table without redrawing the words. Either way the CSV and Markdown copies are (re)written
//! from the table.

#include "hazsim/io/derived_file.hpp"
#include "hazsim/tables/fusion_table_file.hpp"

#include <filesystem>

namespace hazsim {

//! fusion_table.h5, .csv and .md in `directory`.
struct FusionTableFiles {
  std::filesystem::path file, csv, markdown;
};
FusionTableFiles fusion_table_files(const std::filesystem::path& directory);

//! Table III for these caches and settings in `directory` (see above); `force` measures it even
//! when it is up to date. A file there that cannot be read is measured again, as any stale one
//! is. Throws what compute_fusion_table and fusion_table_inputs throw.
Derived<StoredFusionTable> reuse_or_build_fusion_table(const Dataset& dataset, const VisionCache& vision,
                                                       const LanguageCache& language,
                                                       const FusionTableSettings& settings,
                                                       const CacheSources& sources,
                                                       const std::filesystem::path& directory, bool force);

} // namespace hazsim
