#include "hazsim/tables/tempering_build.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/io/h5.hpp"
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

std::optional<std::string> recorded_tempering_inputs_key(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    return std::nullopt;
  }
  try {
    const h5::Node file = h5::Node::open_file(path);
    h5::require_layout(file, FusionTempering::kFiletype, FusionTempering::kVersion);
    return read_provenance(file).inputs_key;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

TemperingSources tempering_sources(const VisionCache& vision, const std::filesystem::path& vision_file,
                                   const LanguageCache& language, const std::filesystem::path& language_file) {
  return TemperingSources{vision_file.string(),           vision.source,
                          vision_source_label(vision),    vision.source_detail,
                          vision.provenance.inputs_key,   language_file.string(),
                          language.model,                 language.trained_on,
                          language.likelihood.truth,      language.provenance.inputs_key};
}

FusionTempering make_tempering(const Dataset& dataset, const TemperingInputs& inputs, const TemperingSources& sources,
                               const std::string& embeddings_sha256, const TemperingSettings& settings) {
  FusionTempering tempering;
  tempering.rows = fit_tempering(inputs, settings);
  tempering.settings = settings;
  tempering.folds = static_cast<int>(inputs.language_likelihood.size());
  tempering.fit_images = inputs.images.size();
  tempering.sources = sources;
  tempering.provenance =
      Provenance{dataset.source_sha256(), embeddings_sha256, std::string(build_info().git_revision),
                 tempering_inputs_key(sources.vision_inputs_key, sources.language_inputs_key, settings)};
  return tempering;
}

TemperingBuild build_or_reuse_tempering(const Dataset& dataset, const VisionCache& vision,
                                        const std::filesystem::path& vision_file, const LanguageCache& language,
                                        const std::filesystem::path& language_file, const TemperingSettings& settings,
                                        const std::filesystem::path& output, bool force) {
  TemperingBuild build;
  const TemperingSources sources = tempering_sources(vision, vision_file, language, language_file);
  const std::string key = tempering_inputs_key(sources.vision_inputs_key, sources.language_inputs_key, settings);
  if (!force && recorded_tempering_inputs_key(output) == key) {
    build.tempering = FusionTempering::load(output);
    return build;
  }
  const TemperingInputs inputs = tempering_inputs(dataset, vision, language);
  build.images_without_vision = inputs.images_without_vision;
  build.images_without_words = inputs.images_without_words;
  build.tempering = make_tempering(dataset, inputs, sources, language.provenance.embeddings_sha256, settings);
  build.tempering.save(output);
  build.rebuilt = true;
  return build;
}

} // namespace hazsim
