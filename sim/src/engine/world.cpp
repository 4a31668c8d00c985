#include "hazsim/engine/world.hpp"

#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/rng.hpp"

namespace hazsim {

std::uint32_t World::draw_image(VertexIndex v) const {
  const Scenario& scenario = experiment_->scenario();
  const auto pool = experiment_->pool(scenario.segment_of_vertex[v]);
  const std::uint32_t image =
      pool.size() == 1 ? pool.front() : pool[RandomStream(scenario.seed, RandomPurpose::image_choice, run, v).below(pool.size())];
  image_[v] = image;
  return image;
}

std::span<const std::uint32_t> World::images() const {
  if (!all_drawn_) {
    for (VertexIndex v = 0; v < image_.size(); ++v) {
      image(v);
    }
    all_drawn_ = true;
  }
  return image_;
}

void sample_world(const Experiment& experiment, std::uint64_t run, World& world) {
  const Scenario& scenario = experiment.scenario();
  world.experiment_ = &experiment;
  world.run = run;
  const auto& starts = scenario.starts;
  world.start = starts.size() == 1 ? starts.front()
                                   : starts[RandomStream(scenario.seed, RandomPurpose::start_choice, run).below(starts.size())];
  if (scenario.images == ImageDraw::fixed) {
    world.image_.assign(experiment.fixed_images().begin(), experiment.fixed_images().end());
    world.all_drawn_ = true;
  } else {
    world.image_.assign(experiment.graph().vertex_count(), World::kNotDrawn);
    world.all_drawn_ = false;
  }
  sample_hazard(experiment, world);
}

int danger_on_entry(const Experiment& experiment, std::uint64_t run, VertexIndex vertex, std::uint64_t visit,
                    std::uint32_t image) {
  const Scenario& scenario = experiment.scenario();
  RandomStream stream = scenario.world == WorldModel::static_world
                            ? RandomStream(scenario.seed, RandomPurpose::static_world, run, vertex)
                            : RandomStream(scenario.seed, RandomPurpose::survival, run, vertex, visit);
  return experiment.observations().draw_danger(image, stream.uniform());
}

} // namespace hazsim
