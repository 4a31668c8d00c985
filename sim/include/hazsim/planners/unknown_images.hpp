#pragma once
//! \file unknown_images.hpp
//! Where a planner that samples worlds (hindsight, pomcp) takes the image of a vertex the team has
//! not observed: from the prior (a level from p(d), then an image of that level) or from the
//! vertex's segment's pool, as a run draws one. Both come from the query's ObservationSimulator,
//! which knows the pools, never the images a run drew. The one declaration of the parameter
//! `unknown` both planners use.

#include "hazsim/map/graph.hpp"
#include "hazsim/planners/observation_simulator.hpp"
#include "hazsim/planners/planner_parameters.hpp"

#include <cstdint>

namespace hazsim {

//! Where a sampled world takes the image of a vertex not yet observed.
enum class UnknownImages { pools, prior };
//! The words of the parameter `unknown` (the planners that sample worlds declare it).
inline const EnumText<UnknownImages> kUnknownImagesWords{{UnknownImages::prior, "prior"}, {UnknownImages::pools, "pools"}};
inline constexpr const char* kUnknownImagesDoc =
    "an unobserved vertex's image: a level from the prior and an image of that level, or from its segment's pool "
    "(knowledge the risk-aware planner does not use)";

//! An image for the unobserved vertex v: simulator.sample_image(v, random) with pools, else
//! simulator.sample_image_from_prior(random).
std::uint32_t sample_unknown_image(const ObservationSimulator& simulator, UnknownImages unknown, VertexIndex v,
                                   RandomStream& random);

} // namespace hazsim
