#pragma once
//! \file map_file.hpp
//! The binary map file, `hazsim-map` version 1: the same content as a node-link JSON map in HDF5,
//! with the links in compressed rows, so a map of millions of vertices loads in about a second and
//! little more memory than the Graph itself. `hazsim map convert` turns one form into the other;
//! the layout is in docs/data-formats.md. A round trip keeps every vertex attribute, every link
//! with its direction as written and its given length; links come back ordered by (source, target).

#include "hazsim/map/graph.hpp"

#include <filesystem>
#include <string>

namespace hazsim {

inline constexpr const char* kMapFiletype = "hazsim-map";
inline constexpr std::int64_t kMapVersion = 1;

//! Writes a graph as a `hazsim-map` file (atomically); `name` becomes the `name` attribute.
void write_map_file(const Graph& graph, const std::filesystem::path& file, const std::string& name = "");

//! Reads and checks a `hazsim-map` file: a problem is an InputError naming the file, the dataset and
//! what is wrong with it (the checks of GraphBuilder, plus the layout of the compressed rows).
Graph read_map_file(const std::filesystem::path& file);

//! True when the file starts with the HDF5 signature (a map given by content, whatever its name).
bool looks_like_hdf5(const std::filesystem::path& file);

} // namespace hazsim
