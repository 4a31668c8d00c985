#pragma once
//! \file fusion_table_file.hpp
//! The measured Table III as a versioned HDF5 file (`hazsim-fusion-table`, version 2, layout in
//! docs/data-formats.md), which the plots in analysis/ read and from which a later
//! `hazsim perceive fusion --table` with the same inputs key prints the table again. The one writer
//! and reader of that file: what it writes, it reads back bit for bit.

#include "hazsim/tables/fusion_table.hpp"
#include "hazsim/tables/fusion_table_report.hpp"
#include "hazsim/io/provenance.hpp"

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace hazsim {

//! Filetype and version of that file.
inline constexpr std::string_view kFusionTableFiletype = "hazsim-fusion-table";
//! Version 2: the caches read as CacheSources (perception/cache_sources.hpp).
inline constexpr std::int64_t kFusionTableVersion = 2;

//! What the file holds.
struct StoredFusionTable {
  FusionTable table;
  CacheSources sources;
  Provenance provenance; //!< inputs_key is fusion_table_provenance(…) of the request that made it
};

//! Writes the `hazsim-fusion-table` file atomically.
void save_fusion_table(const std::filesystem::path& path, const FusionTable& table, const CacheSources& sources,
                       const Provenance& provenance);

//! Reads a file written by save_fusion_table and checks its layout: filetype and version, the
//! shapes of every dataset against the row and repeat counts, row names `vision`, `language`,
//! `VL-1` … in that order with their word counts, finite metrics in range, a prior that is a PMF.
//! Anything else is an InputError naming the file and the object.
StoredFusionTable load_fusion_table(const std::filesystem::path& path);

} // namespace hazsim
