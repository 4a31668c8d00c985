#include "hazsim/engine/world.hpp"

#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/rng.hpp"

namespace hazsim {

void sample_world(const Experiment& experiment, std::uint64_t run, World& world) {
  const Scenario& scenario = experiment.scenario();
  world.run = run;
  const auto& starts = scenario.starts;
  world.start = starts.size() == 1 ? starts.front()
                                   : starts[RandomStream(scenario.seed, RandomPurpose::start_choice, run).below(starts.size())];
  const std::size_t n = experiment.graph().vertex_count();
  if (scenario.images == ImageDraw::fixed) {
    world.image.assign(experiment.fixed_images().begin(), experiment.fixed_images().end());
  } else {
    world.image.resize(n);
    for (VertexIndex v = 0; v < n; ++v) {
      const auto pool = experiment.pool(scenario.segment_of_vertex[v]);
      world.image[v] = pool.size() == 1 ? pool.front()
                                        : pool[RandomStream(scenario.seed, RandomPurpose::image_choice, run, v).below(pool.size())];
    }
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
