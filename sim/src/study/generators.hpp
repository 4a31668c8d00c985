#pragma once
//! \file generators.hpp
//! The four generators of scenario_generator.hpp, one per file (private to the study module).

#include "hazsim/core/rng.hpp"
#include "hazsim/study/scenario_generator.hpp"

#include <string>

namespace hazsim::generators {

GeneratedHazards random_segments(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index);
GeneratedHazards random_blobs(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index);
//! InputError (naming `family_file` and the generator's line) when no decision point exists.
GeneratedHazards decision_point(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index,
                                const std::string& family_file);

//! InputError (naming `family_file` and the generator's line) when fewer vertices than ignitions
//! are neither exit nor start.
GeneratedHazards fire_spread(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index,
                             const std::string& family_file);

//! The stream of draw `draw` of scenario `index`.
inline RandomStream generator_stream(const ResolvedGenerator& generator, std::uint32_t index, std::uint64_t draw,
                                     std::uint64_t part = 0) {
  return RandomStream(generator.spec.seed, RandomPurpose::study_generator, index, draw, part);
}

//! The intact segment that takes every vertex the hazards left.
GeneratedSegment intact_rest(const ResolvedGenerator& generator);

} // namespace hazsim::generators
