#pragma once
//! \file world.hpp
//! The world of one Monte Carlo run: where the team starts, which image each vertex shows, and
//! the danger met on entering a vertex. Every draw comes from a counter-based stream keyed by the
//! run (and vertex, and visit) — never by thread, planner, modality or τ — so run r is the same
//! world in every cell and all comparisons between cells are paired.

#include "hazsim/engine/hazard_timeline.hpp"
#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <vector>

namespace hazsim {

class Experiment;

struct World {
  std::uint64_t run = 0;
  VertexIndex start = 0;
  std::vector<std::uint32_t> image; //!< pool image (ObservationModel index) per vertex, at the start
  HazardTimeline hazard;            //!< how the images change during the mission (empty when static)
};

//! Fills `world` for `run` (reusing its storage), its evolving hazard included.
void sample_world(const Experiment& experiment, std::uint64_t run, World& world);

//! The danger D_j met when the team enters `vertex`, showing pool image `image`, for the `visit`-th
//! time (0-based) in `run`: a fresh draw per entry (per-transition world) or one draw per vertex and
//! run (static world), from the image's true PMF.
int danger_on_entry(const Experiment& experiment, std::uint64_t run, VertexIndex vertex, std::uint64_t visit,
                    std::uint32_t image);

} // namespace hazsim
