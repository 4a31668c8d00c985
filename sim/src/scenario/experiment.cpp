#include "hazsim/scenario/experiment.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/nearest_name.hpp"
#include "hazsim/core/rng.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

namespace hazsim {

Experiment::Experiment(Scenario scenario, const PerceptionInputs& inputs)
    : scenario_(std::move(scenario)), inputs_(inputs) {
  if (!inputs_.dataset) {
    throw std::invalid_argument("Experiment: no dataset");
  }
  if (scenario_needs_vision(scenario_) && !inputs_.vision) {
    throw std::invalid_argument("Experiment: the scenario needs the vision cache");
  }
  if (scenario_needs_language(scenario_) && !inputs_.language) {
    throw std::invalid_argument("Experiment: the scenario needs the language cache");
  }
  scenario_.fusion.prior = prior_pmf(scenario_.prior, *inputs_.dataset);
  resolve_pools();
  if (scenario_needs_tempering(scenario_) && !inputs_.tempering) {
    throw std::invalid_argument("Experiment: the scenario needs the tempering exponents");
  }
  observations_.emplace(*inputs_.dataset, inputs_.language, inputs_.vision, pool_dataset_images_, scenario_.fusion,
                        inputs_.tempering);
  check_modalities();
  build_cells();
  if (!scenario_.baseline.empty()) {
    // Checked when the scenario was read (or by override_baseline), so it resolves here.
    baseline_ = resolve_cell_reference(scenario_.planners, scenario_.baseline).reference;
  }
  build_comparisons();
  resolve_hazard();
  if (scenario_.images == ImageDraw::fixed) {
    for (VertexIndex v = 0; v < graph().vertex_count(); ++v) {
      const auto& pool = pools_[scenario_.segment_of_vertex[v]];
      RandomStream stream(scenario_.seed, RandomPurpose::fixed_image_choice, v);
      fixed_images_.push_back(pool[stream.below(pool.size())]);
    }
  }
}

void Experiment::resolve_pools() {
  const Dataset& dataset = *inputs_.dataset;
  std::map<std::string, std::uint32_t, std::less<>> scene_index;
  for (std::uint32_t s = 0; s < dataset.scenes().size(); ++s) {
    scene_index.emplace(dataset.scenes()[s].id(), s);
  }
  std::vector<std::vector<std::uint32_t>> images_of_scene(dataset.scenes().size());
  for (std::uint32_t i = 0; i < dataset.images().size(); ++i) {
    images_of_scene[dataset.images()[i].scene_index].push_back(i);
  }
  // Pool images are numbered in increasing dataset order, whatever the segments' order.
  std::vector<std::vector<std::uint32_t>> dataset_pools;
  for (std::size_t s = 0; s < scenario_.segments.size(); ++s) {
    const SegmentSpec& segment = scenario_.segments[s];
    std::vector<std::uint32_t> pool;
    for (std::size_t k = 0; k < segment.scenes.size(); ++k) {
      const std::string place = fmt::format("line {} (segments[{}].scenes[{}])", segment.scene_lines[k], s, k);
      const auto found = scene_index.find(segment.scenes[k]);
      if (found == scene_index.end()) {
        throw InputError(segment.file, place, "the dataset has no scene '" + segment.scenes[k] + "'");
      }
      const Scene& scene = dataset.scenes()[found->second];
      if (scene.split != Split::test) {
        throw InputError(segment.file, place,
                         fmt::format("scene '{}' is in the {} split; hazard pools draw test-set images only (the "
                                     "perception models were fitted on train and val)",
                                     segment.scenes[k], split_name(scene.split)));
      }
      const auto& images = images_of_scene[found->second];
      pool.insert(pool.end(), images.begin(), images.end());
    }
    if (pool.empty()) { // a scene without images cannot come from a dataset file, but be sure
      throw InputError(segment.file, fmt::format("line {} (segments[{}])", segment.line, s),
                       "segment '" + segment.name + "' has no image to draw: its scenes hold no test image");
    }
    std::sort(pool.begin(), pool.end());
    dataset_pools.push_back(std::move(pool));
  }
  for (const auto& pool : dataset_pools) {
    pool_dataset_images_.insert(pool_dataset_images_.end(), pool.begin(), pool.end());
  }
  if (!scenario_.hazard.is_static()) {
    // A vertex whose level changes shows an image of its new level: where its segment's pool has
    // none, any test image of that level can appear, so the observation model must hold them.
    std::array<bool, kDangerLevels> lacking{};
    for (const auto& pool : dataset_pools) {
      for (int level = 1; level <= kDangerLevels; ++level) {
        lacking[level - 1] = lacking[level - 1] || std::none_of(pool.begin(), pool.end(), [&](std::uint32_t i) {
                               return dataset.images()[i].mode == level;
                             });
      }
    }
    for (std::uint32_t i = 0; i < dataset.images().size(); ++i) {
      const Image& image = dataset.images()[i];
      if (image.split == Split::test && image.mode >= 1 && lacking[image.mode - 1]) {
        pool_dataset_images_.push_back(i);
      }
    }
  }
  std::sort(pool_dataset_images_.begin(), pool_dataset_images_.end());
  pool_dataset_images_.erase(std::unique(pool_dataset_images_.begin(), pool_dataset_images_.end()),
                             pool_dataset_images_.end());
  for (const auto& pool : dataset_pools) {
    std::vector<std::uint32_t> local;
    for (std::uint32_t image : pool) {
      local.push_back(static_cast<std::uint32_t>(
          std::lower_bound(pool_dataset_images_.begin(), pool_dataset_images_.end(), image) -
          pool_dataset_images_.begin()));
    }
    pools_.push_back(std::move(local));
  }
}

void Experiment::resolve_hazard() {
  if (scenario_.hazard.is_static()) {
    return;
  }
  const ObservationModel& model = *observations_;
  // Every test image the model holds is either in a segment's pool or there for a level some pool lacks.
  std::array<std::vector<std::uint32_t>, kDangerLevels> test_images_of_level;
  for (std::uint32_t i = 0; i < model.image_count(); ++i) {
    test_images_of_level[model.image(i).mode - 1].push_back(i);
  }
  for (const auto& pool : pools_) {
    auto& levels = level_pools_.emplace_back();
    for (std::uint32_t i : pool) {
      levels[model.image(i).mode - 1].push_back(i);
    }
    for (int level = 1; level <= kDangerLevels; ++level) {
      auto& own = levels[level - 1];
      if (!own.empty()) {
        continue;
      }
      if (test_images_of_level[level - 1].empty()) {
        throw InputError(scenario_.file.string(), fmt::format("line {} (hazard.model)", scenario_.hazard.line),
                         fmt::format("no test image of {} has ground truth {}, so a vertex whose hazard reaches "
                                     "level {} could show no image",
                                     inputs_.dataset_file, level, level));
      }
      own = test_images_of_level[level - 1];
    }
  }
  double longest = 0; // the slowest arc's time
  for (ArcIndex a = 0; a < graph().arc_count(); ++a) {
    longest = std::max(longest, graph().arc_time(a, scenario_.speed));
  }
  hazard_horizon_ = static_cast<double>(scenario_.step_cap) * longest;
  // Each run's hazard is computed up to the horizon unless it settles first, which a negative draw
  // can prevent: bound the work of one run.
  constexpr double kMostHazardSteps = 1e5;
  if (scenario_.hazard.model == HazardModel::linear_spread && hazard_horizon_ / scenario_.hazard.step > kMostHazardSteps) {
    throw InputError(scenario_.file.string(), fmt::format("line {} (hazard.step)", scenario_.hazard.step_line),
                     fmt::format("a step of {:g} s needs {:.3g} hazard steps to reach the end of the longest mission "
                                 "possible ({:g} s: step_cap {} times the longest arc's time); at most {:g} are "
                                 "computed per run: set a larger step or a smaller step_cap",
                                 scenario_.hazard.step, hazard_horizon_ / scenario_.hazard.step, hazard_horizon_,
                                 scenario_.step_cap, kMostHazardSteps));
  }
  hazard_adjacency_ = UndirectedAdjacency(graph());
}

void Experiment::check_modalities() const {
  const Dataset& dataset = *inputs_.dataset;
  const ObservationModel& model = *observations_;
  // The image with the fewest usable words, and the one without a vision estimate, if any.
  std::uint32_t fewest = 0;
  std::optional<std::uint32_t> without_vision;
  for (std::uint32_t i = 0; i < model.image_count(); ++i) {
    if (model.word_count(i) < model.word_count(fewest)) {
      fewest = i;
    }
    if (model.image(i).vision == 0 && !without_vision) {
      without_vision = i;
    }
  }
  const auto describe = [&](std::uint32_t pool_image) {
    const Image& image = dataset.images()[model.image(pool_image).dataset_index];
    return fmt::format("image {} of scene {}/{}", image.img_path, image.movie, image.scene);
  };
  for (std::size_t p = 0; p < scenario_.planners.size(); ++p) {
    const PlannerSpec& planner = scenario_.planners[p];
    for (std::size_t m = 0; m < planner.modalities.size(); ++m) {
      const Modality& modality = planner.modalities[m];
      const std::string place = fmt::format("line {} (planners[{}].modalities[{}])", planner.modality_lines[m], p, m);
      if (modality.uses_vision() && without_vision) {
        throw InputError(planner.file, place,
                         fmt::format("{} needs a vision estimate of every pool image, but {} has none in {}",
                                     modality.name(), describe(*without_vision), inputs_.vision_file));
      }
      if (modality.uses_language() && model.word_count(fewest) == 0) {
        throw InputError(planner.file, place,
                         fmt::format("{} needs words a human can say about every pool image, but {} has no usable "
                                     "single word (none of its keywords is a single word with a prediction in {})",
                                     modality.name(), describe(fewest), inputs_.language_file));
      }
      if (modality.tempered()) {
        const std::string mismatch =
            inputs_.tempering->mismatch(inputs_.vision->provenance.inputs_key, inputs_.language->provenance.inputs_key,
                                        scenario_.fusion.likelihood_floor);
        if (!mismatch.empty()) {
          throw InputError(planner.file, place,
                           fmt::format("{} needs exponents fitted on the caches in use, but {} {} (run `hazsim "
                                       "perceive tempering`)",
                                       modality.name(), inputs_.tempering_file, mismatch));
        }
        if (modality.words > inputs_.tempering->max_words()) {
          throw InputError(planner.file, place,
                           fmt::format("{}: {} holds exponents for 1..{} words only (refit with a larger --max-words)",
                                       modality.name(), inputs_.tempering_file, inputs_.tempering->max_words()));
        }
      }
      if (modality.uses_language() && static_cast<std::uint32_t>(modality.words) > model.word_count(fewest)) {
        throw InputError(planner.file, place,
                         fmt::format("k = {} is outside 1..{}: a human can say only {} single words about {}",
                                     modality.words, model.word_count(fewest), model.word_count(fewest),
                                     describe(fewest)));
      }
    }
  }
}

void Experiment::build_cells() {
  for (std::uint32_t p = 0; p < scenario_.planners.size(); ++p) {
    for (const Modality& modality : scenario_.planners[p].modalities) {
      for (int tau : scenario_.taus) {
        cells_.push_back(Cell{p, modality, tau});
      }
    }
  }
}

std::string Experiment::cell_name(std::size_t cell) const {
  const Cell& c = cells_[cell];
  return fmt::format("{}/{}/τ={}", scenario_.planners[c.planner].label, c.modality.name(), c.tau);
}

std::optional<std::size_t> Experiment::find_cell(std::string_view planner, std::string_view modality, int tau) const {
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    const Cell& cell = cells_[c];
    if (scenario_.planners[cell.planner].label == planner && cell.modality.name() == modality && cell.tau == tau) {
      return c;
    }
  }
  return std::nullopt;
}

std::size_t Experiment::require_cell(std::string_view planner, std::string_view modality, int tau) const {
  if (const auto cell = find_cell(planner, modality, tau)) {
    return *cell;
  }
  constexpr std::size_t kExamples = 8;
  std::vector<std::string> examples;
  for (std::size_t c = 0; c < cells_.size() && c < kExamples; ++c) {
    examples.push_back(cell_name(c));
  }
  // A mistyped label or modality is named with the nearest the scenario has.
  std::vector<std::string> labels, modalities;
  for (const PlannerSpec& spec : scenario_.planners) {
    labels.push_back(spec.label);
    if (spec.label == planner) {
      for (const Modality& m : spec.modalities) {
        modalities.push_back(m.name());
      }
    }
  }
  const std::string hint = modalities.empty() ? did_you_mean(planner, labels) : did_you_mean(modality, modalities);
  throw UsageError(fmt::format("the scenario has no cell {}/{}/τ={} (cells are planner label/modality/τ, e.g. {}{}){}",
                               planner, modality, tau, fmt::join(examples, ", "), cells_.size() > kExamples ? ", …" : "",
                               hint));
}

std::optional<std::size_t> Experiment::baseline_cell(std::size_t cell) const {
  if (!baseline_) {
    return std::nullopt;
  }
  const Cell& c = cells_[cell];
  for (std::size_t b = 0; b < cells_.size(); ++b) {
    const Cell& candidate = cells_[b];
    if (scenario_.planners[candidate.planner].label == baseline_->label &&
        candidate.modality.name() == baseline_->modality && candidate.tau == c.tau) {
      return b == cell ? std::nullopt : std::optional<std::size_t>(b);
    }
  }
  return std::nullopt;
}

void Experiment::build_comparisons() {
  compared_.assign(cells_.size(), std::nullopt);
  // Checked when the scenario was read (or by override_comparisons), so each entry resolves here.
  for (const std::string& text : scenario_.comparisons) {
    const ResolvedComparison entry = resolve_comparison(scenario_.planners, text);
    for (const int tau : scenario_.taus) {
      for (std::size_t c = 0; c < cells_.size(); ++c) {
        if (cells_[c].tau != tau) {
          continue;
        }
        if (entry.with_baseline()) {
          if (const std::optional<std::size_t> baseline = baseline_cell(c)) {
            comparisons_.push_back({c, *baseline, true});
          }
        } else if (scenario_.planners[cells_[c].planner].label == entry.cell->label &&
                   cells_[c].modality.name() == entry.cell->modality) {
          const std::size_t against = *find_cell(entry.against->label, entry.against->modality, tau);
          comparisons_.push_back({c, against, false});
          compared_[c] = against;
        }
      }
    }
  }
}

} // namespace hazsim
