#include "hazsim/perception/cache_sources.hpp"

#include <fmt/format.h>

#include <array>
#include <utility>

namespace hazsim {

namespace {

// Every attribute with its field: the one list both directions use.
template <class Sources> auto fields(Sources& s) {
  return std::array{std::pair{"vision_cache", &s.vision_cache},
                    std::pair{"vision_source", &s.vision_source},
                    std::pair{"vision_label", &s.vision_label},
                    std::pair{"vision_detail", &s.vision_detail},
                    std::pair{"vision_inputs_key", &s.vision_inputs_key},
                    std::pair{"language_cache", &s.language_cache},
                    std::pair{"language_model", &s.language_model},
                    std::pair{"language_trained_on", &s.language_trained_on},
                    std::pair{"language_truth", &s.language_truth},
                    std::pair{"language_inputs_key", &s.language_inputs_key},
                    std::pair{"tempering_file", &s.tempering_file},
                    std::pair{"tempering_inputs_key", &s.tempering_inputs_key},
                    std::pair{"tempering_note", &s.tempering_note}};
}

} // namespace

void write_cache_sources(const h5::Node& root, const CacheSources& sources) {
  for (const auto& [name, field] : fields(sources)) {
    root.set_attribute(name, *field);
  }
}

CacheSources read_cache_sources(const h5::Node& root) {
  CacheSources sources;
  for (const auto& [name, field] : fields(sources)) {
    *field = root.string_attribute(name);
  }
  if (sources.vision_source != "surrogate" && sources.vision_source != "import" && sources.vision_source != "none") {
    root.fail("vision_source", fmt::format("is '{}', expected 'surrogate', 'import' or 'none'", sources.vision_source));
  }
  return sources;
}

} // namespace hazsim
