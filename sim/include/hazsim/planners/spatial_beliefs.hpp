#pragma once
//! \file spatial_beliefs.hpp
//! Beliefs that spread: a pairwise Markov random field over the map's adjacency, so that a vertex
//! the team has observed dangerous raises the danger it expects at the unobserved vertices near it
//! (hazards come in segments and blobs). The hidden variable of a vertex is the ground-truth level
//! d_v of the image it shows. Between adjacent vertices u, v (an arc either way) the model says
//!
//!     P(d_u = a | d_v = b) = λ [a = b] + (1 − λ) P(a),
//!
//! with P the prior p(d) and λ ∈ [0, 1) the `coupling`: with probability λ a neighbour shares the
//! level, otherwise it is drawn afresh from the prior. Its pairwise potential is
//! ψ(a, b) = P(a, b) / (P(a) P(b)) = λ [a = b] / P(a) + (1 − λ) (a term with P(a) = 0 is left out).
//!
//! An observed vertex o is evidence, not a variable: it keeps the team's belief b_o and tells each
//! unobserved neighbour v the factor Σ_a b_o(a) ψ(a, d_v) — on one arc, exactly the model's
//! prediction of d_v from b_o. The marginals of the unobserved vertices come from loopy belief
//! propagation (Pearl 1988; Yedidia, Freeman & Weiss 2003, "Understanding belief propagation and
//! its generalizations"): exact where the unobserved vertices form a forest
//! (tests/planners/spatial_beliefs_test.cpp checks it against enumeration), an approximation on the map's
//! cycles. Messages are updated in place in vertex order until none moves by more than
//! `tolerance`, at most `iterations` sweeps: deterministic, O(iterations · |E| · 5). λ is fitted on
//! generated families (study/spatial_coupling_fit.hpp), never on those a planner is scored on.

#include "hazsim/core/danger.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/map/graph_identity.hpp"
#include "hazsim/map/undirected_adjacency.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

//! λ as fitted on the training families (scenarios/families/training/, under the uniform prior) by
//! `hazsim fit spatial scenarios/families/training/*.toml`; tests/study/spatial_coupling_fit_test.cpp
//! checks that the fit still gives it. The default of the planners' `coupling`.
inline constexpr double kFittedCoupling = 0.7981;

struct SpatialBeliefSettings {
  double coupling = 0;           //!< λ ∈ [0, 1); 0: no spread, every unobserved vertex keeps the prior
  std::uint32_t iterations = 50; //!< sweeps of belief propagation at most
  double tolerance = 1e-9;       //!< stop when no message entry moved by more than this
};

class SpatialBeliefs {
public:
  //! std::invalid_argument for λ outside [0, 1), no iterations or a negative tolerance.
  explicit SpatialBeliefs(SpatialBeliefSettings settings);

  //! The beliefs with spread: observed vertices (observed[v] != 0) keep beliefs[v]; every other
  //! vertex gets its marginal under the field given the observed ones. `prior` is p(d).
  //! The result is valid until the next call.
  std::span<const DangerPmf> spread(const Graph& graph, std::span<const DangerPmf> beliefs,
                                    std::span<const std::uint8_t> observed, const DangerPmf& prior);

  //! Sweeps the last spread() took (≤ iterations).
  std::uint32_t last_sweeps() const { return last_sweeps_; }
  const SpatialBeliefSettings& settings() const { return settings_; }

private:
  // Σ_a f(a) ψ(a, ·), normalised, into `out`.
  void propagate(const DangerPmf& f, const DangerPmf& prior, DangerPmf& out) const;
  // The three steps of spread: the observed neighbours' evidence of each unobserved vertex, the
  // sweeps of loopy belief propagation among the unobserved, and their marginals into result_.
  void gather_evidence(std::span<const DangerPmf> beliefs, std::span<const std::uint8_t> observed,
                       const DangerPmf& prior);
  void pass_messages(std::span<const std::uint8_t> observed, const DangerPmf& prior);
  void marginals(std::span<const std::uint8_t> observed, const DangerPmf& prior);

  SpatialBeliefSettings settings_;
  // The map's adjacency, rebuilt when another map is passed.
  GraphIdentity adjacency_map_;
  UndirectedAdjacency adjacency_;
  // Per unobserved vertex: the evidence of its observed neighbours; per adjacency slot (u's list
  // position of v): the message v → u.
  std::vector<DangerPmf> evidence_, message_, result_;
  std::uint32_t last_sweeps_ = 0;
};

} // namespace hazsim
