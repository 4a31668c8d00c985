#include "hazsim/data/dataset_stats.hpp"

#include "hazsim/data/keyword_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <numeric>
#include <set>

namespace hazsim {

DatasetStats compute_stats(const Dataset& dataset) {
  DatasetStats stats;
  stats.images = dataset.images().size();
  stats.scenes = dataset.scenes().size();
  std::set<std::string> movies;
  for (const Scene& scene : dataset.scenes()) {
    movies.insert(scene.movie);
    ++stats.split_scenes[static_cast<std::size_t>(scene.split)];
  }
  stats.movies = movies.size();
  for (const Image& image : dataset.images()) {
    ++stats.split_images[static_cast<std::size_t>(image.split)];
    ++stats.mode_counts[static_cast<std::size_t>(image.mode - 1)];
    ++stats.images_by_vote_total[std::accumulate(image.votes.begin(), image.votes.end(), 0)];
    stats.tied_images += has_tied_mode(image.votes) ? 1 : 0;
  }
  std::set<std::string> unique;
  for (const KeywordTuple& tuple : dataset.keywords()) {
    const std::string normalized = normalize_keyword(tuple.text);
    stats.single_word_tuples += is_single_word(normalized) ? 1 : 0;
    unique.insert(normalized);
  }
  stats.keyword_tuples = dataset.keywords().size();
  stats.unique_keywords = unique.size();
  return stats;
}

namespace {
nlohmann::ordered_json per_split(const std::array<std::size_t, kSplitCount>& counts) {
  nlohmann::ordered_json object;
  for (int s = 0; s < kSplitCount; ++s) {
    object[std::string(split_name(static_cast<Split>(s)))] = counts[static_cast<std::size_t>(s)];
  }
  return object;
}

std::size_t with_total(const DatasetStats& stats, int total) {
  auto it = stats.images_by_vote_total.find(total);
  return it == stats.images_by_vote_total.end() ? 0 : it->second;
}
} // namespace

std::string stats_json(const DatasetStats& stats) {
  nlohmann::ordered_json object;
  object["images"] = stats.images;
  object["movies"] = stats.movies;
  object["scenes"] = stats.scenes;
  object["splits"] = per_split(stats.split_images);
  object["split_scenes"] = per_split(stats.split_scenes);
  object["keyword_tuples"] = stats.keyword_tuples;
  object["unique_keywords"] = stats.unique_keywords;
  object["single_word_tuples"] = stats.single_word_tuples;
  object["mode_counts"] = stats.mode_counts;
  object["images_15_votes"] = with_total(stats, 15);
  object["images_14_votes"] = with_total(stats, 14);
  nlohmann::ordered_json totals;
  for (const auto& [total, count] : stats.images_by_vote_total) {
    totals[std::to_string(total)] = count;
  }
  object["images_by_vote_total"] = totals;
  object["tied_images"] = stats.tied_images;
  return object.dump(2) + "\n";
}

std::string stats_text(const DatasetStats& stats) {
  auto splits = [](const std::array<std::size_t, kSplitCount>& c) {
    return fmt::format("train {} / val {} / test {}", c[0], c[1], c[2]);
  };
  std::string text;
  text += fmt::format("{:<22}{}\n", "images", stats.images);
  text += fmt::format("{:<22}{}\n", "movies and series", stats.movies);
  text += fmt::format("{:<22}{}\n", "scenes", stats.scenes);
  text += fmt::format("{:<22}{}\n", "images per split", splits(stats.split_images));
  text += fmt::format("{:<22}{}\n", "scenes per split", splits(stats.split_scenes));
  text += fmt::format("{:<22}{} ({} single-word, {:.1f} %)\n", "keyword tuples", stats.keyword_tuples,
                      stats.single_word_tuples,
                      stats.keyword_tuples ? 100.0 * static_cast<double>(stats.single_word_tuples) /
                                                 static_cast<double>(stats.keyword_tuples)
                                           : 0.0);
  text += fmt::format("{:<22}{}\n", "unique keywords", stats.unique_keywords);
  text += fmt::format("{:<22}{}\n", "images per mode 1..5", fmt::join(stats.mode_counts, " "));
  std::string totals;
  for (const auto& [total, count] : stats.images_by_vote_total) {
    totals += fmt::format("{}{} with {} votes", totals.empty() ? "" : ", ", count, total);
  }
  text += fmt::format("{:<22}{}\n", "votes per image", totals);
  text += fmt::format("{:<22}{}\n", "tied top votes", stats.tied_images);
  return text;
}

} // namespace hazsim
