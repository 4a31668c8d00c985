#pragma once
//! \file map_source.hpp
//! How a scenario's `[map]` section names its base map, and the function that reads it. The
//! scenario reader does no I/O itself: whoever parses a scenario passes a MapResolver —
//! scenario_loader.hpp's reads the files from disk, a test may hand over a graph it built.

#include "hazsim/map/graph.hpp"

#include <filesystem>
#include <functional>
#include <string>

namespace hazsim {

//! The `file` and `edges` keys of `[map]`, as written, with their places for messages.
struct MapReference {
  std::filesystem::path scenario_file; //!< the scenario file that gives `file` (with `extends`, maybe a base)
  std::filesystem::path edges_scenario_file; //!< the one that gives `edges`
  std::string file;        //!< "@data/…", relative to the directory of scenario_file, or absolute
  std::string edges;       //!< the authors' edge file; empty when not given
  std::string file_place;  //!< "line N (map.file)"
  std::string edges_place; //!< "line N (map.edges)"; empty when not given
};

//! The base map and what it was read from (files and their SHA-256, recorded in the results).
struct ResolvedMap {
  Graph graph;
  std::string source;
  std::string content_key; //!< the files' SHA-256 alone, whatever path named them (a sweep's inputs key)
};

//! Reads the map a reference names; problems are InputErrors naming the scenario and the key.
using MapResolver = std::function<ResolvedMap(const MapReference&)>;

} // namespace hazsim
