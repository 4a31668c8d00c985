#pragma once
//! \file igraph_pickle.hpp
//! A python-igraph Graph pickle as a map: the MESPP graphs the paper's authors published with their
//! earlier search code (basfora/milp_mespp `graphs/`: Hollinger & Singh's office G60V and museum
//! G70V, …). tools/igraph_pickle_to_map.py reads the pickle with python-igraph (a restricted
//! unpickler: igraph.Graph and nothing else) and prints node-link JSON — vertex ids are the graphs'
//! own `label`s, links undirected, no coordinates (docs/data-formats.md). The converted map is kept
//! in the cache, named by the pickle's SHA-256, so each pickle is converted once (`hazsim data
//! prepare` converts the data directory's ahead of time) and an edited one again.

#include "hazsim/map/graph.hpp"

#include <filesystem>

namespace hazsim {

//! True for the names of pickles: `.p`, `.pkl`, `.pickle`.
bool is_pickle_name(const std::filesystem::path& file);

//! The converted map of `pickle` in the cache, converting it first when it is not there yet.
//! InputError with the converter's one line when the pickle is not a graph (or python-igraph is
//! missing).
std::filesystem::path converted_pickle_map(const std::filesystem::path& pickle);

//! The graph of `pickle` (converted_pickle_map, then read as node-link JSON).
Graph read_igraph_pickle(const std::filesystem::path& pickle);

} // namespace hazsim
