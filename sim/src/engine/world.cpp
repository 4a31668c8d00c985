#include "hazsim/engine/world.hpp"

#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/rng.hpp"

namespace hazsim {

namespace {
// u of the danger draw on the `visit`-th entry of `vertex`: the (run, vertex, visit) stream, or the
// (run, vertex) stream in a static world.
double entry_uniform(const Experiment& experiment, std::uint64_t run, VertexIndex vertex, std::uint64_t visit) {
  const Scenario& scenario = experiment.scenario();
  RandomStream stream = scenario.world == WorldModel::static_world
                            ? RandomStream(scenario.seed, RandomPurpose::static_world, run, vertex)
                            : RandomStream(scenario.seed, RandomPurpose::survival, run, vertex, visit);
  return stream.uniform();
}
} // namespace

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

int World::danger_on_entry(VertexIndex vertex, std::uint64_t visit, std::uint32_t image) const {
  if (experiment_->scenario().world != WorldModel::static_world && visit > 0) {
    // A later visit of the per-transition world has a draw of its own, rarely met twice.
    return hazsim::danger_on_entry(*experiment_, run, vertex, visit, image);
  }
  VertexDraws& draws = draws_[vertex];
  if (draws.uniform_stamp != generation_) {
    draws.entry_uniform = entry_uniform(*experiment_, run, vertex, visit);
    draws.uniform_stamp = generation_;
  }
  return experiment_->observations().draw_danger(image, draws.entry_uniform);
}

std::span<const std::uint32_t> World::words_said(VertexIndex vertex, std::uint32_t k) const {
  VertexDraws& draws = draws_[vertex];
  if (draws.words_stamp != generation_ || draws.words_count < k) {
    const std::uint32_t available = experiment_->observations().word_count(image(vertex));
    // As many as any cell hears, or k when the image has fewer words (which the draw refuses).
    const std::uint32_t count = std::max(k, std::min(available, most_words_));
    RandomStream words(experiment_->scenario().seed, RandomPurpose::word_sampling, run, vertex);
    sample_without_replacement(words, available, count, scratch_);
    draws.words_begin = static_cast<std::uint32_t>(said_.size());
    draws.words_count = count;
    draws.words_stamp = generation_;
    said_.insert(said_.end(), scratch_.begin(), scratch_.end());
  }
  return std::span(said_).subspan(draws.words_begin, draws.words_count);
}

void sample_world(const Experiment& experiment, std::uint64_t run, World& world) {
  const Scenario& scenario = experiment.scenario();
  world.experiment_ = &experiment;
  world.run = run;
  const std::size_t n = experiment.graph().vertex_count();
  if (++world.generation_ == 0 || world.draws_.size() != n) { // wrapped, or another map: forget every draw
    world.draws_.assign(n, World::VertexDraws{});
    world.generation_ = 1;
  }
  world.said_.clear();
  world.most_words_ = 0;
  for (const Cell& cell : experiment.cells()) {
    if (cell.modality.uses_language()) {
      world.most_words_ = std::max(world.most_words_, static_cast<std::uint32_t>(cell.modality.words));
    }
  }
  const auto& starts = scenario.starts;
  world.start = starts.size() == 1 ? starts.front()
                                   : starts[RandomStream(scenario.seed, RandomPurpose::start_choice, run).below(starts.size())];
  if (scenario.images == ImageDraw::fixed) {
    world.image_.assign(experiment.fixed_images().begin(), experiment.fixed_images().end());
    world.all_drawn_ = true;
  } else {
    world.image_.assign(n, World::kNotDrawn);
    world.all_drawn_ = false;
  }
  sample_hazard(experiment, world);
}

int danger_on_entry(const Experiment& experiment, std::uint64_t run, VertexIndex vertex, std::uint64_t visit,
                    std::uint32_t image) {
  return experiment.observations().draw_danger(image, entry_uniform(experiment, run, vertex, visit));
}

} // namespace hazsim
