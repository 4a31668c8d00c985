#include "hazsim/data/scene_summary.hpp"

#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"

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

ExportTable scene_summaries_table(const std::vector<SceneSummary>& scenes) {
  ExportTable table{"scenes", scenes.size(), {}, {"scene"}};
  table.columns = {
      text_column("scene", [&scenes](std::size_t r) { return scenes[r].id; }),
      integer_column("images", [&scenes](std::size_t r) { return static_cast<std::int64_t>(scenes[r].images); }),
      real_column("mean_level", [&scenes](std::size_t r) { return scenes[r].mean_level; })
          .titled("mean level")
          .shown(fixed(2)),
      integer_column("mode", [&scenes](std::size_t r) { return scenes[r].mode; }),
  };
  for (int d = 1; d <= kDangerLevels; ++d) { // images whose ground truth D̃ is d
    const auto level = static_cast<std::size_t>(d - 1);
    table.columns.push_back(integer_column(fmt::format("level_{}", d), [&scenes, level](std::size_t r) {
                              return static_cast<std::int64_t>(scenes[r].levels[level]);
                            }).titled(fmt::format("D={}", d)));
  }
  return table;
}

std::string scene_summaries_text(const std::vector<SceneSummary>& scenes) {
  return table_text(scene_summaries_table(scenes));
}

std::string scene_summaries_csv(const std::vector<SceneSummary>& scenes) {
  return table_csv(scene_summaries_table(scenes));
}

} // namespace hazsim
