#pragma once
//! \file vision_cache.hpp
//! The vision perception cache (`hazsim-vision-cache`): the CNN's danger estimate y_V and
//! confidence vector for every image of the dataset — imported from a real CNN, or produced by
//! the calibrated surrogate, which every derived file and table names as such — and the
//! cross-validated vision likelihood l_V.

#include "hazsim/core/danger.hpp"
#include "hazsim/perception/likelihood_io.hpp"
#include "hazsim/io/provenance.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hazsim {

struct VisionCache {
  static constexpr std::string_view kFiletype = "hazsim-vision-cache";
  static constexpr std::int64_t kVersion = 1;

  // Per image, in the order of Dataset::images().
  std::vector<std::int8_t> prediction; //!< y_V in 1..5; 0 when the image has no prediction
  std::vector<DangerPmf> confidence;   //!< the confidence vector c; all zero without prediction

  StoredLikelihood likelihood; //!< l_V(i | d)

  std::string source;        //!< "import" (real CNN outputs) or "surrogate"
  std::string source_detail; //!< import: file and its SHA-256; surrogate: row, parameters, seed
  //! The same as a JSON object, for programs: surrogate {"model", "like", "target", "seed",
  //! "noise_sd", "lapse_rate", "temperature", "smoothing", "fit"}; import {"file", "sha256",
  //! "format", "rows"}. Empty in files written before it existed.
  std::string source_parameters;
  Provenance provenance;

  bool is_surrogate() const { return source == "surrogate"; }
  bool has_prediction(std::size_t image) const { return prediction[image] != 0; }

  void save(const std::filesystem::path& path) const;
  //! Reads and checks a cache; `image_count` is the dataset's number of images (checked).
  static VisionCache load(const std::filesystem::path& path, std::size_t image_count);
};

} // namespace hazsim
