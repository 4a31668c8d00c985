#include "hazsim/engine/mission_observation_simulator.hpp"

#include "hazsim/core/danger_draw.hpp"
#include "hazsim/scenario/experiment.hpp"
#include "hazsim/sensing/observation_model.hpp"

namespace hazsim {

MissionObservationSimulator::MissionObservationSimulator(const Experiment& experiment, const Modality& modality)
    : experiment_(experiment), model_(experiment.observations()), modality_(modality) {}

std::uint32_t MissionObservationSimulator::image_count() const {
  return static_cast<std::uint32_t>(model_.image_count());
}

std::span<const std::uint32_t> MissionObservationSimulator::pool(VertexIndex v) const {
  return experiment_.pool(experiment_.scenario().segment_of_vertex[v]);
}

std::uint32_t MissionObservationSimulator::sample_image(VertexIndex v, RandomStream& random) const {
  const std::span<const std::uint32_t> images = pool(v);
  return images.size() == 1 ? images.front() : images[random.below(images.size())];
}

std::uint32_t MissionObservationSimulator::sample_image_from_prior(RandomStream& random) const {
  const int level = level_at(model_.fusion().prior, random.uniform());
  return sample_image_of_level(level, random);
}

std::uint32_t MissionObservationSimulator::sample_image_of_level(int level, RandomStream& random) const {
  if (!images_by_level_ready_) { // on first use only: most missions never ask
    for (std::uint32_t image = 0; image < model_.image_count(); ++image) {
      images_of_level_[static_cast<std::size_t>(model_.image(image).mode - 1)].push_back(image);
    }
    images_by_level_ready_ = true;
  }
  const std::vector<std::uint32_t>& images = images_of_level_[static_cast<std::size_t>(level - 1)];
  if (images.empty()) {
    return static_cast<std::uint32_t>(random.below(model_.image_count()));
  }
  return images[random.below(images.size())];
}

const DangerPmf& MissionObservationSimulator::truth(std::uint32_t image) const { return model_.image(image).truth; }

int MissionObservationSimulator::sample_danger(std::uint32_t image, RandomStream& random) const {
  return model_.draw_danger(image, random.uniform());
}

DangerPmf MissionObservationSimulator::observe(std::uint32_t image, RandomStream& words) const {
  if (modality_.knows_map() || modality_.kind == ModalityKind::no_sensor) {
    return model_.initial_belief(modality_, image);
  }
  return model_.observe(modality_, image, words, word_scratch_);
}

std::vector<BeliefOutcome> MissionObservationSimulator::outcomes(std::uint32_t image) const {
  return model_.outcomes(modality_, image);
}

std::vector<BeliefOutcome> MissionObservationSimulator::belief_model_outcomes(int level) const {
  if (modality_.kind == ModalityKind::no_sensor) {
    return {BeliefOutcome{model_.fusion().prior, 1.0}};
  }
  return model_.belief_model_outcomes(modality_, level);
}

} // namespace hazsim
