#include "hazsim/tables/fusion_caches.hpp"

#include "hazsim/vision/vision_perception.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/perception/cache_checks.hpp"

namespace hazsim {

FusionCaches load_fusion_caches(const Dataset& dataset, const std::string& vision_file, const std::string& language_file) {
  FusionCaches caches;
  caches.vision_file = vision_file.empty() ? paths::default_vision_cache() : std::filesystem::path(vision_file);
  caches.language_file = language_file.empty() ? paths::default_language_cache() : std::filesystem::path(language_file);
  require_cache_file(caches.vision_file, "vision", "hazsim perceive vision");
  require_cache_file(caches.language_file, "language", "hazsim perceive language");
  caches.vision = VisionCache::load(caches.vision_file, dataset.images().size());
  caches.language = LanguageCache::load(caches.language_file, dataset.keywords().size());
  require_same_dataset(caches.vision_file, caches.vision.provenance, dataset);
  require_same_dataset(caches.language_file, caches.language.provenance, dataset);
  return caches;
}

CacheSources sources_of(const FusionCaches& caches) {
  CacheSources sources;
  describe_vision_cache(sources, caches.vision, caches.vision_file);
  describe_language_cache(sources, caches.language, caches.language_file);
  return sources;
}

} // namespace hazsim
