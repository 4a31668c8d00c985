#pragma once
//! \file observation_simulator.hpp
//! What a planner may simulate of the team's sensing, to plan on what it would see: which images a
//! vertex may show (its segment's pool, which the scenario states), the danger an image deals, and
//! the belief the cell's modality would form on observing it. Nothing here depends on the images a
//! run actually drew, so a planner that uses it still cannot see the truth of a vertex the team
//! has not observed (tests/planners/planner_query_test.cpp). The engine implements it for every mission
//! (engine/mission_observation_simulator.hpp); a query without one has `observations == nullptr`.

#include "hazsim/core/danger.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/fusion/belief_outcome.hpp"
#include "hazsim/map/graph.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hazsim {

class ObservationSimulator {
public:
  virtual ~ObservationSimulator() = default;

  //! Pool images (indices 0 … image_count() − 1) in all.
  virtual std::uint32_t image_count() const = 0;
  //! The images vertex v may show: its segment's pool, in the scenario's order.
  virtual std::span<const std::uint32_t> pool(VertexIndex v) const = 0;
  //! An image for v as a run draws one: uniformly from its pool.
  virtual std::uint32_t sample_image(VertexIndex v, RandomStream& random) const = 0;
  //! An image knowing only the prior: a danger level d drawn from p(d), then uniformly one of the
  //! pool images whose ground-truth level is d (any pool image when none is).
  virtual std::uint32_t sample_image_from_prior(RandomStream& random) const = 0;
  //! An image of ground-truth level `level` (1 … 5): uniformly among the pool images of that
  //! level, any pool image when none is (what sample_image_from_prior does after drawing a level).
  virtual std::uint32_t sample_image_of_level(int level, RandomStream& random) const = 0;
  //! p_j: the image's true danger PMF (its annotators' votes, normalised).
  virtual const DangerPmf& truth(std::uint32_t image) const = 0;
  //! A danger level drawn from p_j, as entering a vertex showing the image draws it.
  virtual int sample_danger(std::uint32_t image, RandomStream& random) const = 0;
  //! The belief the team would hold about a vertex showing `image` once it observed it with the
  //! cell's modality, its words drawn from `words` (no-sensor: the prior; full-knowledge and the
  //! oracle: what they are told).
  virtual DangerPmf observe(std::uint32_t image, RandomStream& words) const = 0;
  //! Every belief observe() may return for `image`, each once, with its probability (the exact
  //! distribution over the words a human may say; one outcome when no words are said). The
  //! beliefs equal observe()'s up to the last bits (the words are fused in another order).
  virtual std::vector<BeliefOutcome> outcomes(std::uint32_t image) const = 0;
  //! The same in the team's own belief model: the beliefs an observation of a vertex of danger
  //! level `level` (1 … 5) may give when its estimates follow the likelihoods the fusion uses (one
  //! outcome, the prior, without a sensor).
  virtual std::vector<BeliefOutcome> belief_model_outcomes(int level) const = 0;
};

} // namespace hazsim
