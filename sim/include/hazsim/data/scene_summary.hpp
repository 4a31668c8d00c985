#pragma once
//! \file scene_summary.hpp
//! The scenes of one split of the dataset with their size and danger, as `hazsim data scenes`
//! lists them: what a scenario's `[[segments]]` may draw from (the test scenes) and how dangerous
//! each is. A scene's mean level is the mean over its images of Σ d·p(d), p the image's vote PMF;
//! its levels count its images by ground truth D̃; its mode is the most common D̃ (ties: the lower).

#include "hazsim/data/dataset.hpp"
#include "hazsim/io/table.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace hazsim {

struct SceneSummary {
  std::string id;         //!< "movie/scene"
  std::size_t images = 0;
  double mean_level = 0;  //!< mean over the images of the vote PMF's mean level
  std::array<std::size_t, kDangerLevels> levels{}; //!< images with D̃ = 1 … 5
  int mode = 0;           //!< the most common D̃ (ties: the lower)
};

//! Every scene of `split` that has an image, ordered by id.
std::vector<SceneSummary> scene_summaries(const Dataset& dataset, Split split);

//! The table, declared once (io/table.hpp): scene, images, mean_level, mode, level_1 … level_5.
ExportTable scene_summaries_table(const std::vector<SceneSummary>& scenes);

//! Its aligned text for people, one line per scene after a header.
std::string scene_summaries_text(const std::vector<SceneSummary>& scenes);
//! CSV with the header `scene,images,mean_level,mode,level_1,level_2,level_3,level_4,level_5`
//! (the mean level in full precision).
std::string scene_summaries_csv(const std::vector<SceneSummary>& scenes);

} // namespace hazsim
