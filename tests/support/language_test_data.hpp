#pragma once
// A small synthetic world for language-perception tests: words whose vectors cluster by danger
// level, a dataset whose annotators say them, and both written to files like the real ones.

#include "hazsim/language/classifier.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/core/rng.hpp"

#include "test_support.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

namespace hazsim::testing {

inline constexpr int kSyntheticDimensions = 6;
inline constexpr int kWordsPerLevel = 3;

//! The word j of level L: "d<L>w<j>".
inline std::string level_word(int level, int j) { return fmt::format("d{}w{}", level, j); }

//! Vectors: level L's words lie around 3·e_L (axes 0..4), spread a little along axis 5 and by j.
inline EmbeddingTable synthetic_embeddings() {
  EmbeddingTable table;
  table.dimensions = kSyntheticDimensions;
  for (int level = 1; level <= kDangerLevels; ++level) {
    for (int j = 0; j < kWordsPerLevel; ++j) {
      table.words.push_back(level_word(level, j));
      for (int axis = 0; axis < kSyntheticDimensions; ++axis) {
        const float centre = axis == level - 1 ? 3.0f : 0.0f;
        const float spread = axis == kSyntheticDimensions - 1 ? 0.3f * static_cast<float>(j) : 0.1f * static_cast<float>(j);
        table.values.push_back(centre + spread);
      }
    }
  }
  table.words.push_back("unused");
  table.values.insert(table.values.end(), static_cast<std::size_t>(kSyntheticDimensions), 1.0f);
  return table;
}

//! Scenes of 4 images; every image has one central level (by scene and image), 12 votes there and
//! 3 at a neighbour, and keyword tuples: its level's words rated with the central level, its word
//! 2 once more rated with the neighbour, a multi-word keyword, a word without a vector and one typed untidily.
inline Dataset synthetic_language_dataset(int train_scenes = 8, int val_scenes = 4, int test_scenes = 3) {
  std::vector<Image> images;
  std::vector<KeywordTuple> keywords;
  const std::array<int, 3> scenes{train_scenes, val_scenes, test_scenes};
  int scene_number = 0;
  for (int split = 0; split < 3; ++split) {
    for (int s = 0; s < scenes[static_cast<std::size_t>(split)]; ++s, ++scene_number) {
      for (int k = 0; k < 4; ++k) {
        const int level = 1 + (scene_number + k) % kDangerLevels;
        const int neighbour = level == kDangerLevels ? level - 1 : level + 1;
        Image image;
        image.movie = fmt::format("m{}", split);
        image.scene = fmt::format("s{}", scene_number);
        image.key = std::to_string(k);
        image.img_path = fmt::format("{}/{}/img{}.png", image.movie, image.scene, k);
        image.split = static_cast<Split>(split);
        image.votes[static_cast<std::size_t>(level - 1)] = 12;
        image.votes[static_cast<std::size_t>(neighbour - 1)] = 3;
        image.mode = level;
        const auto index = static_cast<std::uint32_t>(images.size());
        for (int j = 0; j < kWordsPerLevel; ++j) {
          keywords.push_back({index, level_word(level, j), level});
        }
        keywords.push_back({index, level_word(level, 2), neighbour});
        keywords.push_back({index, level_word(level, 1) + " " + level_word(level, 2), level});
        keywords.push_back({index, "notaword", level});
        keywords.push_back({index, "  " + level_word(level, 2) + " ", level});
        keywords.back().text[2] = 'D'; // "  D<L>w2 ": trimmed and lower-cased to a known word
        images.push_back(std::move(image));
      }
    }
  }
  return Dataset::from_records(std::move(images), std::move(keywords), "synthetic-language", "synthetic");
}

//! The synthetic dataset and word vectors, in files (for the cache builder and the CLI).
struct SyntheticLanguageFiles {
  TempDir directory;
  std::filesystem::path dataset_file = directory / "dataset.h5";
  std::filesystem::path store_file = directory / "glove.h5";
  Dataset dataset = synthetic_language_dataset();
  EmbeddingStore store;

  SyntheticLanguageFiles() {
    dataset.save(dataset_file);
    EmbeddingStore::save(store_file, synthetic_embeddings(), EmbeddingSource{"synthetic", "glove-text", "synthetic-vectors"});
    store = EmbeddingStore::load(store_file);
  }
};

//! Three well-separated clusters, levels 1, 3 and 5 around (0, 0), (4, 4) and (8, 0), with
//! `per_class` points each (each cluster is linearly separable from the other two).
inline void triangle_clusters(int per_class, FeatureMatrix& features, std::vector<int>& labels, std::uint64_t seed = 3) {
  features.resize(3 * per_class, 2);
  labels.clear();
  RandomStream stream(seed, RandomPurpose::test);
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < per_class; ++i) {
      const Eigen::Index row = c * per_class + i;
      features(row, 0) = 4.0 * c + 0.5 * stream.normal();
      features(row, 1) = (c == 1 ? 4.0 : 0.0) + 0.5 * stream.normal();
      labels.push_back(1 + 2 * c);
    }
  }
}

} // namespace hazsim::testing
