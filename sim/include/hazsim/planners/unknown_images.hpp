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

//! The parameter `unknown`: "prior" (the default) or "pools".
ParameterSpec unknown_images_parameter();
//! The value of `unknown` among resolved parameters.
UnknownImages unknown_images(const PlannerParameters& parameters);

//! An image for the unobserved vertex v: simulator.sample_image(v, random) with pools, else
//! simulator.sample_image_from_prior(random).
std::uint32_t sample_unknown_image(const ObservationSimulator& simulator, UnknownImages unknown, VertexIndex v,
                                   RandomStream& random);

} // namespace hazsim
