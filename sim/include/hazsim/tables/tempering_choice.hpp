#pragma once
//! \file tempering_choice.hpp
//! Which exponents of tempered fusion (fusion/tempering.hpp) an offline table or measurement with
//! VLt rows uses: a file named on the command line, else the default file when it belongs to the
//! caches in use, else none, with a note saying why.

#include "hazsim/fusion/tempering.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <optional>
#include <string>

namespace hazsim {

//! The exponents a table or measurement of VLt rows uses, and where they came from.
struct TemperingChoice {
  std::optional<FusionTempering> tempering; //!< nothing: no VLt rows
  std::string file;                         //!< the file read ("" when none)
  std::string note;                         //!< without exponents: why (for the output)
};

//! `explicit_file` when given — InputError when it is not a readable tempering file or was fitted
//! on other caches or another floor (FusionTempering::mismatch); else the default file
//! (paths::default_fusion_tempering) when it exists and matches; else nothing, with a note that
//! says why (no file; a stale file).
//! Fills the tempering part of `sources`: the file chosen, or the note that says why none was.
void describe_tempering_choice(CacheSources& sources, const TemperingChoice& choice);

TemperingChoice choose_tempering(const std::string& explicit_file, const VisionCache& vision,
                                 const LanguageCache& language, double likelihood_floor);

} // namespace hazsim
