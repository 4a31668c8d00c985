#pragma once
//! \file map_path.hpp
//! The one rule for the paths a scenario's `[map]` gives (`file`, `edges`): "@data/…" is inside the
//! data directory, an absolute path is itself, and any other path is relative to the directory of
//! the scenario file that writes it. Reading a map, rebasing an extending scenario's paths and
//! anchoring a generated scenario's all follow it.

#include <filesystem>
#include <optional>
#include <string_view>

namespace hazsim {

inline constexpr std::string_view kDataPathPrefix = "@data/";
//! What a scenario or a command says when "@data/" names no directory.
inline constexpr std::string_view kNoDataDirectory =
    "no data directory found for '@data/' (set HAZSIM_DATA, or run `make setup`)";

//! Whether `path` is relative to the scenario file that writes it (neither "@data/…" nor absolute).
bool map_path_is_relative(std::string_view path);

//! "@data/REST" as a file: REST in the data directory (paths::locate_data), or, when the data
//! directory lacks it, in the cache's copy of the upstream data (where the set-up fetches a part an
//! older data directory does not hold, e.g. mespp_graphs/). Nothing when no data directory is found.
std::optional<std::filesystem::path> resolve_data_path(std::string_view path);

} // namespace hazsim
