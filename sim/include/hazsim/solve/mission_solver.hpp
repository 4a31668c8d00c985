#pragma once
//! \file mission_solver.hpp
//! The planning limit (docs/semantics.md §4, "The planning limit"): the exact maximal success probability of a mission
//! under the scenario's own generative model, by dynamic programming over information states.
//!
//! The model solved is the scenario's (planners/information_model.hpp, built from the mission's
//! own ObservationSimulator): each vertex's image drawn uniformly and independently from its
//! segment's pool (`images = per-run`); observing a vertex shows the belief the modality forms of
//! its image (vision: from y_V; words: from the multiset of the k words' y_L, drawn without
//! replacement); full-knowledge knows every vertex's D̃ from the start; entering a vertex showing
//! image I survives with s(I) = P(D ≤ τ), a fresh draw at every entry (`per-transition`) or one
//! draw per run (`static`); the sensing range and the step cap as in a mission. The dynamic
//! programme is planners/information_state_solver.hpp, the one the `optimal` planner follows. The
//! oracle's value is the expectation over every joint image assignment of the safest walk's
//! survival (with every image known, re-entering never helps and the safest path is optimal).

#include "hazsim/map/graph.hpp"
#include "hazsim/planners/information_state_solver.hpp"
#include "hazsim/sensing/modality.hpp"

#include <cstdint>
#include <vector>

namespace hazsim {

class Experiment;

struct SolveOptions {
  //! The most information states (or, for the oracle, joint image assignments) the solver may
  //! visit; beyond it, solve_mission throws a SolverLimitError saying how far it got.
  std::uint64_t max_states = 2'000'000;
  //! The scenario's own model, or the team's belief model (information_model.hpp).
  SolvedModel model = SolvedModel::scenario;
};

struct StartValue {
  VertexIndex start = kNoVertex;
  double success = 0; //!< the optimal success probability from this start
};

struct SolveResult {
  std::vector<StartValue> starts; //!< in the scenario's order
  double success = 0;             //!< the mean over the starts (each is drawn with equal probability)
  std::uint64_t states = 0;       //!< information states memoised (oracle: image assignments enumerated)
};

//! solve_mission throws SolverLimitError (information_state_solver.hpp) when the map, modality or
//! image pools are too large for SolveOptions::max_states, or the scenario asks for what the
//! solver does not model (an evolving hazard, closures, fixed images).

//! The exact optimal success of `modality` at τ in `experiment`'s scenario.
SolveResult solve_mission(const Experiment& experiment, const Modality& modality, int tau,
                          const SolveOptions& options = {});

} // namespace hazsim
