#pragma once
//! \file language_table_file.hpp
//! The measured Table II as a versioned HDF5 file (`hazsim-language-table`, version 2, layout in
//! docs/data-formats.md): its rows, the tuple counts they were measured on and the provenance of
//! the inputs, so that a later `hazsim perceive language --table` with the same inputs key prints
//! it again instead of refitting eight classifiers. The one writer and reader of that file.

#include "hazsim/tables/language_table.hpp"

#include <cstdint>
#include <filesystem>
#include <string_view>

namespace hazsim {

inline constexpr std::string_view kLanguageTableFiletype = "hazsim-language-table";
inline constexpr std::int64_t kLanguageTableVersion = 2; // 2: each row's solver

//! Writes `table` to `path` atomically (nothing is left at `path` if writing fails).
void save_language_table(const std::filesystem::path& path, const LanguageTable& table);

//! Reads a table back and checks it: layout, shapes, known model names, metrics in range and
//! consistent tuple counts. Anything else is an InputError naming the file and the object.
LanguageTable load_language_table(const std::filesystem::path& path);

} // namespace hazsim
