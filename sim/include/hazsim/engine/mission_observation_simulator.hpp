#pragma once
//! \file mission_observation_simulator.hpp
//! The ObservationSimulator a mission hands its planner: the experiment's segments, pools and
//! observation model, with the cell's modality. It holds no world, so it cannot tell which image a
//! run drew anywhere.

#include "hazsim/planners/observation_simulator.hpp"
#include "hazsim/sensing/modality.hpp"

#include <array>
#include <vector>

namespace hazsim {

class Experiment;
class ObservationModel;

class MissionObservationSimulator final : public ObservationSimulator {
public:
  //! Holds references only: made for every mission, it costs nothing until used.
  MissionObservationSimulator(const Experiment& experiment, const Modality& modality);

  std::uint32_t image_count() const override;
  std::span<const std::uint32_t> pool(VertexIndex v) const override;
  std::uint32_t sample_image(VertexIndex v, RandomStream& random) const override;
  std::uint32_t sample_image_from_prior(RandomStream& random) const override;
  std::uint32_t sample_image_of_level(int level, RandomStream& random) const override;
  const DangerPmf& truth(std::uint32_t image) const override;
  int sample_danger(std::uint32_t image, RandomStream& random) const override;
  DangerPmf observe(std::uint32_t image, RandomStream& words) const override;
  std::vector<BeliefOutcome> outcomes(std::uint32_t image) const override;
  std::vector<BeliefOutcome> belief_model_outcomes(int level) const override;

private:
  const Experiment& experiment_;
  const ObservationModel& model_;
  Modality modality_;
  // Pool images by ground-truth level, gathered at the first sample_image_of_level. Mutable
  // state is safe: one simulator serves one mission on one thread.
  mutable std::array<std::vector<std::uint32_t>, kDangerLevels> images_of_level_;
  mutable bool images_by_level_ready_ = false;
  mutable std::vector<std::uint32_t> word_scratch_;
};

} // namespace hazsim
