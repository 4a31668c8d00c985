#pragma once
//! \file tempering_build.hpp
//! Making the tempering file (`<results>/perception/fusion_tempering.h5`) from the two perception
//! caches: its inputs key names both caches' inputs keys and every fit setting, and the file is
//! refitted only when that key differs from the one on disk.

#include "hazsim/fusion/tempering.hpp"
#include "hazsim/tables/tempering_fit.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace hazsim {

//! The inputs key of exponents fitted with these settings on the caches with these inputs keys.
std::string tempering_inputs_key(const std::string& vision_inputs_key, const std::string& language_inputs_key,
                                 const TemperingSettings& settings);

//! The inputs key recorded in the tempering file at `path`, or nothing when there is no readable
//! file of this layout there.
std::optional<std::string> recorded_tempering_inputs_key(const std::filesystem::path& path);

//! What the fit reads, named for the file: the caches' files, sources and keys.
TemperingSources tempering_sources(const VisionCache& vision, const std::filesystem::path& vision_file,
                                   const LanguageCache& language, const std::filesystem::path& language_file);

//! Fits the exponents on `inputs` (tempering_inputs of the caches named by `sources`) and records
//! where they came from; `embeddings_sha256` is the language cache's, for the provenance.
FusionTempering make_tempering(const Dataset& dataset, const TemperingInputs& inputs, const TemperingSources& sources,
                               const std::string& embeddings_sha256, const TemperingSettings& settings);

//! A tempering file fitted, or found up to date.
struct TemperingBuild {
  FusionTempering tempering;
  bool rebuilt = false; //!< false when the file at the output was up to date
  std::size_t images_without_vision = 0, images_without_words = 0; //!< left out of a fit (0 when reused)
};

//! The exponents for these caches and settings at `output`: reused when the file there records
//! the same inputs key (and `force` is false), else fitted and saved atomically.
TemperingBuild build_or_reuse_tempering(const Dataset& dataset, const VisionCache& vision,
                                        const std::filesystem::path& vision_file, const LanguageCache& language,
                                        const std::filesystem::path& language_file, const TemperingSettings& settings,
                                        const std::filesystem::path& output, bool force);

} // namespace hazsim
