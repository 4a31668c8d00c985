#pragma once
//! \file cache_sources.hpp
//! Which perception caches a file was made from — the vision cache, the language cache, the
//! tempering exponents — and how to name them in reports: one record, written as the same root
//! attributes (`@vision_*`, `@language_*`, `@tempering_*`; docs/data-formats.md, "Cache sources")
//! by every file that reads caches (the fusion table, the tempering file, the reliability file,
//! results.h5), and read back by one reader. A cache that was not read has an empty file name
//! (and `vision_source` "none").

#include "hazsim/io/h5.hpp"

#include <string>

namespace hazsim {

struct CacheSources {
  std::string vision_cache;          //!< the vision cache file read ("" when none was)
  std::string vision_source = "none"; //!< "surrogate", "import", or "none"
  std::string vision_label;          //!< how tables name it, e.g. "surrogate CNN like VGG-13"
  std::string vision_detail;         //!< VisionCache::source_detail
  std::string vision_inputs_key;
  std::string language_cache;        //!< the language cache file read ("" when none was)
  std::string language_model;        //!< LanguageCache::model
  std::string language_trained_on;
  std::string language_truth;        //!< what l_L's columns condition on ("mode" or "rating")
  std::string language_inputs_key;
  std::string tempering_file;        //!< the exponents of tempered fusion read ("" when none were)
  std::string tempering_inputs_key;
  std::string tempering_note;        //!< without exponents where a reader wanted some: why

  bool has_vision() const { return vision_source != "none"; }
  bool has_tempering() const { return !tempering_file.empty(); }
};

//! The thirteen attributes on `root`.
void write_cache_sources(const h5::Node& root, const CacheSources& sources);
//! Reads them back; InputError (naming the file and the attribute) when one is missing or
//! `vision_source` is not one of its three values.
CacheSources read_cache_sources(const h5::Node& root);

} // namespace hazsim
