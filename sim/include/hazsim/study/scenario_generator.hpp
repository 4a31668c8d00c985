#pragma once
//! \file scenario_generator.hpp
//! The generators of a scenario family: given the base scenario (its map, starts, exits and
//! segments) and the generator's parameters, scenario `index` of the family gets its hazards —
//! which vertices show which test scenes. Every draw comes from RandomStream(generator seed,
//! RandomPurpose::study_generator, index, …), so scenario `index` is the same whatever the count,
//! the variants or the order in which a study makes them.
//!   random-segments  each base segment independently stays intact (probability
//!                    `intact_probability`) or gets one hazard scene drawn uniformly; a damaged
//!                    segment's pool also holds the intact scene with probability `mixed_probability`
//!                    (a disaster does not hit every place of a segment alike)
//!   random-blobs     `blobs` centres drawn without replacement among the vertices, each with a
//!                    hazard scene; every vertex within `radius` arcs of a centre (links taken both
//!                    ways) is damaged with probability `hazard_probability` by the first blob that
//!                    covers it; everything else is intact
//!   decision-point   one start drawn among the base's starts; the baseline's route from it (the
//!                    fewest arcs to the nearest exit, ties as the shortest-path planner breaks
//!                    them); a centre drawn on that route (start excluded) such that an exit stays
//!                    reachable from the start without entering the ball of `radius` arcs around it;
//!                    that ball gets one hazard scene, everything else is intact
//!   fire-spread      the base's own segments and scenes; `ignitions` vertices drawn without
//!                    replacement among those neither exit nor start burn from time 0, and the fire
//!                    spreads between compartments (ignition-spread, exponential delays) at a rate
//!                    drawn log-uniformly on [rate_low, rate_high]; the planners know the model
//!                    when `known` (default)

#include "hazsim/data/dataset.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/study/family.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! One segment of a generated scenario.
struct GeneratedSegment {
  std::string name;
  std::vector<VertexIndex> vertices; //!< empty with `remaining`
  bool remaining = false;            //!< takes every vertex no other segment has
  std::vector<std::string> scenes;
};

//! The hazards of one generated scenario.
struct GeneratedHazards {
  std::vector<GeneratedSegment> segments;
  std::optional<VertexIndex> start; //!< replaces the base's starts (decision-point)
  std::optional<toml::table> hazard; //!< replaces the base's `[hazard]` (fire-spread)
  std::string summary;              //!< one line saying what was drawn
};

//! The generator with its scenes resolved and checked against the dataset's test split.
struct ResolvedGenerator {
  GeneratorSpec spec;
  std::string intact_scene;
  std::vector<std::string> hazard_scenes;
};

//! Fills in the default scenes (GeneratorSpec) and checks every scene: InputError naming the
//! family file and the generator's line for a scene that is not in the test split.
ResolvedGenerator resolve_generator(const FamilySpec& family, const Dataset& dataset);

//! The hazards of scenario `index` of the family; InputError when the generator cannot place
//! them on this map (e.g. no decision point with an intact way round it).
GeneratedHazards generate_hazards(const ResolvedGenerator& generator, const Scenario& base, std::uint32_t index,
                                  const std::string& family_file);

} // namespace hazsim
