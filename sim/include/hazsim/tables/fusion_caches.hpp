#pragma once
//! \file fusion_caches.hpp
//! The two perception caches every fusion computation reads (Table III, the tempering fit, the
//! reliability of ŝ), found at their default places unless named, loaded and checked to be made
//! from the dataset in use — so that no result mixes estimates of two datasets.

#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <filesystem>
#include <string>

namespace hazsim {

struct FusionCaches {
  std::filesystem::path vision_file;
  std::filesystem::path language_file;
  VisionCache vision;
  LanguageCache language;
};

//! Loads the vision and language caches (`<results>/perception/{vision,language}_cache.h5` for an
//! empty name). UsageError naming the command that makes a missing one; InputError for a bad file
//! or one made from another dataset.
FusionCaches load_fusion_caches(const Dataset& dataset, const std::string& vision_file, const std::string& language_file);

//! The two caches as a file records them (perception/cache_sources.hpp; no tempering part).
CacheSources sources_of(const FusionCaches& caches);

} // namespace hazsim
