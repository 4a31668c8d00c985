#pragma once
//! \file mission_solver.hpp
//! The planning limit (docs/semantics.md §4, "The planning limit"): the exact maximal success probability of a mission
//! under the scenario's own generative model, by dynamic programming over information states.
//!
//! The model solved is the scenario's: each vertex's image drawn uniformly and independently from
//! its segment's pool (`images = per-run`); observing a vertex reveals what the modality reveals of
//! its image (no-sensor nothing, vision its y_V, full-knowledge its ground truth D̃ from the start,
//! the oracle the image itself from the start); entering a vertex showing image I survives with
//! s(I) = P(D ≤ τ), a fresh draw at every entry (`per-transition`) or one draw per run (`static`);
//! the sensing range and the step cap as in a mission. Because the images are independent, the
//! team's knowledge factorises per vertex: what it observed there, and how many entries it has
//! survived there — surviving is evidence about the image, so a second entry survives with
//! E[s²]/E[s] over the images still possible, not E[s]. The value of an information state is
//! the maximum over the next vertex of P(survive entering it) × the value after it (1 at an exit),
//! an expectation over what the arrival's observations reveal; memoised on (vertex, arcs walked,
//! knowledge), so the answer is exact, with no sampling. The oracle's value is the expectation over
//! every joint image assignment of the safest path's survival (with every image known, re-entering
//! never helps and the safest path is optimal).

#include "hazsim/map/graph.hpp"
#include "hazsim/sensing/modality.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace hazsim {

class Experiment;

struct SolveOptions {
  //! The most information states (or, for the oracle, joint image assignments) the solver may
  //! visit; beyond it, solve_mission throws a SolverLimitError saying how far it got.
  std::uint64_t max_states = 2'000'000;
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

//! The map, modality or image pools are too large for SolveOptions::max_states, or the scenario
//! asks for what the solver does not model (an evolving hazard, closures, fixed images, words).
class SolverLimitError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

//! The exact optimal success of `modality` at τ in `experiment`'s scenario.
SolveResult solve_mission(const Experiment& experiment, const Modality& modality, int tau,
                          const SolveOptions& options = {});

} // namespace hazsim
