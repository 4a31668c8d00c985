#pragma once
//! \file dataset_stats.hpp
//! The dataset's statistics, as `hazsim data info` prints them.

#include "hazsim/data/dataset.hpp"

#include <array>
#include <cstddef>
#include <map>
#include <string>

namespace hazsim {

struct DatasetStats {
  std::size_t images = 0;
  std::size_t movies = 0; //!< distinct movie/series names
  std::size_t scenes = 0;
  std::array<std::size_t, kSplitCount> split_images{};
  std::array<std::size_t, kSplitCount> split_scenes{};
  std::size_t keyword_tuples = 0;
  std::size_t unique_keywords = 0;    //!< distinct trimmed, lower-cased keyword texts
  std::size_t single_word_tuples = 0; //!< tuples whose keyword is one word
  std::array<std::size_t, kDangerLevels> mode_counts{};
  std::map<int, std::size_t> images_by_vote_total; //!< e.g. {14: 11, 15: 991}
  std::size_t tied_images = 0;                      //!< images whose top vote count is tied
};

DatasetStats compute_stats(const Dataset& dataset);

//! One JSON object with the keys images, movies, scenes, splits, split_scenes, keyword_tuples,
//! unique_keywords, single_word_tuples, mode_counts, images_15_votes, images_14_votes,
//! images_by_vote_total, tied_images.
std::string stats_json(const DatasetStats& stats);

//! A few aligned lines for people.
std::string stats_text(const DatasetStats& stats);

} // namespace hazsim
