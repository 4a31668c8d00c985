#pragma once
// Small synthetic datasets and perception caches for tests that must not depend on the real
// data: every number in them is known to the test.

#include "hazsim/perception/cross_validation.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/core/rng.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace hazsim::testing {

struct SyntheticSpec {
  int train_scenes = 6;
  int val_scenes = 3;
  int test_scenes = 2;
  int images_per_scene = 8;
  int words_per_image = 6;
  std::uint64_t seed = 7;
  double vote_spread = 0.9; //!< sd, in levels, of the votes around an image's central level
};

//! Images whose central level is uniform on 1..5, 15 votes scattered around it, and keywords
//! "w<k>" rated by the votes. Scene names are "s<k>", movies "m<split>".
inline Dataset synthetic_dataset(const SyntheticSpec& spec = {}) {
  std::vector<Image> images;
  std::vector<KeywordTuple> keywords;
  const std::array<int, 3> scenes{spec.train_scenes, spec.val_scenes, spec.test_scenes};
  int scene_number = 0;
  for (int split = 0; split < 3; ++split) {
    for (int s = 0; s < scenes[static_cast<std::size_t>(split)]; ++s, ++scene_number) {
      for (int k = 0; k < spec.images_per_scene; ++k) {
        RandomStream stream(spec.seed, RandomPurpose::test, static_cast<std::uint64_t>(images.size()));
        const int centre = 1 + static_cast<int>(stream.below(5));
        Image image;
        image.movie = fmt::format("m{}", split);
        image.scene = fmt::format("s{}", scene_number);
        image.key = std::to_string(k);
        image.img_path = fmt::format("{}/{}/{}/img{}.png", split_name(static_cast<Split>(split)), image.movie,
                                     image.scene, k);
        image.split = static_cast<Split>(split);
        std::vector<int> ratings;
        for (int v = 0; v < 15; ++v) {
          const int rating = std::clamp(static_cast<int>(std::lround(centre + spec.vote_spread * stream.normal())), 1, 5);
          ++image.votes[static_cast<std::size_t>(rating - 1)];
          ratings.push_back(rating);
        }
        image.mode = ground_truth_level(image.votes);
        for (int w = 0; w < spec.words_per_image; ++w) {
          keywords.push_back({static_cast<std::uint32_t>(images.size()), fmt::format("w{}", w),
                              ratings[static_cast<std::size_t>(w) % ratings.size()]});
        }
        images.push_back(std::move(image));
      }
    }
  }
  return Dataset::from_records(std::move(images), std::move(keywords), "synthetic-sha256", "synthetic");
}

//! A language cache for `dataset` whose prediction for each keyword is `predict(tuple)` (1..5, or
//! 0 for an out-of-vocabulary word), with the likelihood cross-validated over train+val.
template <class Predict>
LanguageCache synthetic_language_cache(const Dataset& dataset, Predict predict, int folds = 3) {
  LanguageCache cache;
  std::vector<std::uint32_t> scenes;
  std::vector<int> truth, predicted;
  for (const KeywordTuple& tuple : dataset.keywords()) {
    const int level = predict(tuple);
    cache.kind.push_back(level == 0 ? KeywordKind::out_of_vocabulary : KeywordKind::single_word);
    cache.prediction.push_back(static_cast<std::int8_t>(level));
    DangerPmf pmf{};
    if (level != 0) {
      pmf[static_cast<std::size_t>(level - 1)] = 1;
    }
    cache.probabilities.push_back(pmf);
    const Image& image = dataset.images()[tuple.image];
    if (level != 0 && image.split != Split::test) {
      scenes.push_back(image.scene_index);
      truth.push_back(image.mode);
      predicted.push_back(level);
    }
  }
  const CrossValidatedLikelihood likelihood =
      cross_validate_fixed_predictions(scenes, dataset.scenes().size(), truth, predicted, folds);
  cache.likelihood = stored_likelihood(likelihood, "mode");
  // The predictions are fixed, so a tuple's out-of-fold prediction is its prediction.
  for (const KeywordTuple& tuple : dataset.keywords()) {
    const std::size_t k = cache.cv_prediction.size();
    const Image& image = dataset.images()[tuple.image];
    const bool in_folds = cache.prediction[k] != 0 && image.split != Split::test;
    cache.cv_prediction.push_back(in_folds ? cache.prediction[k] : 0);
    cache.cv_fold.push_back(in_folds ? likelihood.folds.fold_of_scene[image.scene_index] : -1);
  }
  cache.model = "synthetic";
  cache.model_parameters = "{}";
  cache.trained_on = "train";
  cache.provenance = Provenance{dataset.source_sha256(), "", "test", "synthetic-language"};
  return cache;
}

} // namespace hazsim::testing
