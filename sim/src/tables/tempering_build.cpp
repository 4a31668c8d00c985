#include "hazsim/tables/tempering_build.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace hazsim {
namespace {

// Raised whenever this module's code changes what the file holds for the same inputs.
constexpr int kTemperingRevision = 1;

} // namespace

std::string tempering_inputs_key(const std::string& vision_inputs_key, const std::string& language_inputs_key,
                                 const TemperingSettings& settings) {
  const std::string text = fmt::format(
      "{} {}\nrevision {}\nvision {}\nlanguage {}\nmax_words {}\ndraws {}\nseed {}\nprior {:.17g}\nfloor {:.17g}\n"
      "alpha {:.17g} {:.17g}\n",
      FusionTempering::kFiletype, FusionTempering::kVersion, kTemperingRevision, vision_inputs_key,
      language_inputs_key, settings.max_words, settings.draws, settings.seed,
      fmt::join(settings.fusion.prior, ","), settings.fusion.likelihood_floor, settings.alpha_min, settings.alpha_max);
  return sha256_bytes(text);
}

FusionTempering make_tempering(const Dataset& dataset, const TemperingInputs& inputs, const CacheSources& sources,
                               const std::string& embeddings_sha256, const TemperingSettings& settings) {
  FusionTempering tempering;
  tempering.rows = fit_tempering(inputs, settings);
  tempering.settings = settings;
  tempering.folds = static_cast<int>(inputs.language_likelihood.size());
  tempering.fit_images = inputs.images.size();
  tempering.images_without_vision = inputs.images_without_vision;
  tempering.images_without_words = inputs.images_without_words;
  tempering.sources = sources;
  tempering.provenance =
      Provenance{dataset.source_sha256(), embeddings_sha256, std::string(build_info().git_revision),
                 tempering_inputs_key(sources.vision_inputs_key, sources.language_inputs_key, settings)};
  return tempering;
}

Derived<FusionTempering> reuse_or_build_tempering(const Dataset& dataset, const VisionCache& vision,
                                                  const std::filesystem::path& vision_file,
                                                  const LanguageCache& language,
                                                  const std::filesystem::path& language_file,
                                                  const TemperingSettings& settings,
                                                  const std::filesystem::path& output, bool force) {
  CacheSources sources;
  describe_vision_cache(sources, vision, vision_file);
  describe_language_cache(sources, language, language_file);
  const std::string key = tempering_inputs_key(sources.vision_inputs_key, sources.language_inputs_key, settings);
  return reuse_or_build(
      output, {FusionTempering::kFiletype, FusionTempering::kVersion}, key, force, FusionTempering::load,
      [&] {
        return make_tempering(dataset, tempering_inputs(dataset, vision, language), sources,
                              language.provenance.embeddings_sha256, settings);
      },
      [](const FusionTempering& tempering, const std::filesystem::path& file) { tempering.save(file); });
}

} // namespace hazsim
