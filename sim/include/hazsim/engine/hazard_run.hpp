#pragma once
//! \file hazard_run.hpp
//! One run's evolving hazard as `hazsim hazard` prints it: the drawn parameters, every step's z and
//! each vertex's level changes, so that the model can be checked from the output alone.

#include "hazsim/hazard/ignition_spread.hpp"
#include "hazsim/hazard/linear_spread.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hazsim {

struct HazardRun {
  std::uint64_t run = 0;
  UndirectedAdjacency adjacency;
  LinearSpreadDraws draws;                                //!< linear-spread
  std::vector<std::vector<double>> z;                    //!< linear-spread: z(t) per step t = 0, 1, …
  IgnitionSpreadDraws ignition;                           //!< ignition-spread
  std::vector<std::vector<std::pair<double, int>>> changes; //!< per vertex: [time, level], from time 0
};

//! The hazard of `run` under `hazard`. `experiment` is the scenario loaded with the static model
//! (which gives each vertex's image at the start, hence z_v(0) where no segment sets `initial`).
//! linear-spread's steps are computed until time `until` (seconds), or until the hazard has settled
//! (every level 5 for good), whichever comes first, at most `max_steps` steps; ignition-spread's
//! changes until `until`.
HazardRun simulate_hazard_run(const Experiment& experiment, const HazardSpec& hazard, std::uint64_t run, double until,
                              std::uint64_t max_steps);

//! One JSON document. linear-spread: {model, step, run, vertices: [{id, growth, initial, changes}],
//! links: [{source, target, spread}], steps: [{time, z}]} (z in the order of `vertices`);
//! ignition-spread: {model, run, vertices: [{id, ignition, changes}], links: [{source, target,
//! delay}]} (ignition null when never, a link once per direction).
std::string hazard_run_json(const Experiment& experiment, const HazardSpec& hazard, const HazardRun& run);
//! The same for people: the parameters, then each vertex's level changes.
std::string hazard_run_text(const Experiment& experiment, const HazardSpec& hazard, const HazardRun& run);

} // namespace hazsim
