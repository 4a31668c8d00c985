#pragma once
//! \file tempering_build.hpp
//! Making the tempering file (`<results>/perception/fusion_tempering.h5`) from the two perception
//! caches: its inputs key names both caches' inputs keys and every fit setting, and the file is
//! refitted only when that key differs from the one on disk (io/derived_file.hpp).

#include "hazsim/fusion/tempering.hpp"
#include "hazsim/io/derived_file.hpp"
#include "hazsim/tables/tempering_fit.hpp"

#include <filesystem>
#include <string>

namespace hazsim {

//! The inputs key of exponents fitted with these settings on the caches with these inputs keys.
std::string tempering_inputs_key(const std::string& vision_inputs_key, const std::string& language_inputs_key,
                                 const TemperingSettings& settings);

//! Fits the exponents on `inputs` (tempering_inputs of the caches named by `sources`) and records
//! where they came from; `embeddings_sha256` is the language cache's, for the provenance.
FusionTempering make_tempering(const Dataset& dataset, const TemperingInputs& inputs, const CacheSources& sources,
                               const std::string& embeddings_sha256, const TemperingSettings& settings);

//! The exponents for these caches and settings at `output`: reused when the file there records
//! the same inputs key (and `force` is false), else fitted and saved atomically.
Derived<FusionTempering> reuse_or_build_tempering(const Dataset& dataset, const VisionCache& vision,
                                                  const std::filesystem::path& vision_file,
                                                  const LanguageCache& language,
                                                  const std::filesystem::path& language_file,
                                                  const TemperingSettings& settings,
                                                  const std::filesystem::path& output, bool force);

} // namespace hazsim
