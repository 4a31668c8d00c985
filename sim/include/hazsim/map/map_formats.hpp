#pragma once
//! \file map_formats.hpp
//! The map formats hazsim reads and writes — node-link JSON, the authors' text files, the binary
//! map file (map_file.hpp), and python-igraph pickles read through a converter (igraph_pickle.hpp)
//! — and the one reader that tells them apart by name or content.
//!
//! The authors' school graph (basfora/milp_sim, `School_Image_{V,E}Graph_original.txt`): two text
//! files, each a title line, a column line (`ID X Y`, `ID v1 v2`) and one whitespace-separated row
//! per vertex (id, x, y) or undirected edge (id, v1, v2).
//!
//! hazsim's own format is JSON in NetworkX's node-link layout, so that maps can be written with
//! `networkx.node_link_data(G)`:
//! ```json
//! {"directed": false, "multigraph": false, "graph": {"name": "…"},
//!  "nodes": [{"id": 1, "x": 0.0, "y": 2.5, "floor": 0, "room": "Cafe", "exit": true}, …],
//!  "links": [{"source": 1, "target": 2, "length": 3.0}, …]}
//! ```
//! Ids are integers or strings; every node attribute but `id` is optional. NetworkX 3.4 may write
//! the link list under "edges": both names are read. Unknown keys are errors (a misspelt `lenght`
//! would otherwise silently become a Euclidean length).
//!
//! The JSON is read as a stream of SAX events, one node or link at a time (json_member_stream.hpp),
//! and written one element at a time, so a map of 10⁶ vertices needs little more memory than its
//! Graph. For maps that large, the binary `hazsim-map` file (map_file.hpp) loads several times faster.

#include "hazsim/map/graph.hpp"

#include <filesystem>
#include <string>

namespace hazsim {

//! Reads the authors' vertex and edge files.
Graph read_authors_graph(const std::filesystem::path& vertices_file, const std::filesystem::path& edges_file);

//! Parses node-link JSON text; `origin` names it in messages.
Graph parse_node_link(const std::string& text, const std::string& origin);
//! Reads a node-link JSON file.
Graph read_node_link(const std::filesystem::path& file);

//! The node-link JSON of a graph (ids written back as integers when they were read as integers;
//! only lengths that were given are written, so a reload derives the same lengths).
std::string node_link_json(const Graph& graph, const std::string& name = "");
//! Writes node-link JSON atomically.
void write_node_link(const Graph& graph, const std::filesystem::path& file, const std::string& name = "");

//! True for the names of binary map files: `.h5` and `.hdf5`.
bool is_map_file_name(const std::filesystem::path& file);
//! Writes a map in the form its name asks for: a `hazsim-map` file for `.h5`/`.hdf5`, else node-link JSON.
void write_map(const Graph& graph, const std::filesystem::path& file, const std::string& name = "");

//! The edge file that belongs to an authors' vertex file: "…VGraph…" with "VGraph" → "EGraph".
std::filesystem::path authors_edges_file(const std::filesystem::path& vertices_file);

//! The forms a map file can have.
enum class MapForm { node_link, map_file, igraph_pickle, authors };
//! The form of a map file by its name or content, as read_map decides it.
MapForm map_form(const std::filesystem::path& file);

//! Reads a map by its file name or content: `.json` is node-link; `.h5`, `.hdf5` or a file that
//! starts with the HDF5 signature is a `hazsim-map` file (map_file.hpp); `.p`, `.pkl`, `.pickle` is
//! a python-igraph pickle (igraph_pickle.hpp); anything else is the
//! authors' vertex file, with its edge file beside it (authors_edges_file) unless `edges_file` is given.
Graph read_map(const std::filesystem::path& file, const std::filesystem::path& edges_file = {});

} // namespace hazsim
