#include "hazsim/data/scene_summary.hpp"

#include "hazsim/io/csv_field.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>

namespace hazsim {

std::vector<SceneSummary> scene_summaries(const Dataset& dataset, Split split) {
  std::map<std::string, SceneSummary> by_id;
  for (const Image& image : dataset.images()) {
    if (image.split != split) {
      continue;
    }
    const std::string id = dataset.scenes()[image.scene_index].id();
    SceneSummary& scene = by_id[id];
    scene.id = id;
    const DangerPmf pmf = pmf_from_votes(image.votes);
    double mean = 0;
    for (int d = 1; d <= kDangerLevels; ++d) {
      mean += d * pmf[static_cast<std::size_t>(d - 1)];
    }
    scene.mean_level += mean; // a sum until every image is in, in dataset order
    ++scene.images;
    ++scene.levels[static_cast<std::size_t>(image.mode - 1)];
  }
  std::vector<SceneSummary> scenes;
  for (auto& [id, scene] : by_id) {
    scene.mean_level /= static_cast<double>(scene.images);
    scene.mode = static_cast<int>(std::max_element(scene.levels.begin(), scene.levels.end()) - scene.levels.begin()) + 1;
    scenes.push_back(std::move(scene));
  }
  return scenes;
}

std::string scene_summaries_text(const std::vector<SceneSummary>& scenes) {
  std::size_t width = 5;
  for (const SceneSummary& scene : scenes) {
    width = std::max(width, scene.id.size());
  }
  std::string text = fmt::format("{:<{}}  {:>6}  {:>10}  {:>4}", "scene", width, "images", "mean level", "mode");
  for (int d = 1; d <= kDangerLevels; ++d) {
    text += fmt::format("  {:>4}", fmt::format("D={}", d)); // images whose ground truth D̃ is d
  }
  text += "\n";
  for (const SceneSummary& scene : scenes) {
    text += fmt::format("{:<{}}  {:>6}  {:>10.2f}  {:>4}", scene.id, width, scene.images, scene.mean_level, scene.mode);
    for (std::size_t count : scene.levels) {
      text += fmt::format("  {:>4}", count);
    }
    text += "\n";
  }
  return text;
}

std::string scene_summaries_csv(const std::vector<SceneSummary>& scenes) {
  std::string text = "scene,images,mean_level,mode,level_1,level_2,level_3,level_4,level_5\n";
  for (const SceneSummary& scene : scenes) {
    text += fmt::format("{},{},{},{},{}\n", csv_field(scene.id), scene.images, scene.mean_level, scene.mode,
                        fmt::join(scene.levels, ","));
  }
  return text;
}

} // namespace hazsim
