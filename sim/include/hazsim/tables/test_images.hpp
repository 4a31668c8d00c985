#pragma once
//! \file test_images.hpp
//! The test images as the measurements of fusion (Table III, the reliability of ŝ) see them: per
//! image its dataset index, its vision estimate y_V and the language estimates y_L of its usable
//! keywords, and the two mean likelihoods they are fused with. Each measurement keeps its own kind
//! of ground truth (the mode D̃, or the vote PMF), so the image type is a parameter.

#include "hazsim/data/dataset.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/perception/likelihood_matrix.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <cstddef>
#include <string_view>
#include <vector>

namespace hazsim {

template <class Image>
struct TestImages {
  std::vector<Image> images;
  LikelihoodMatrix vision_likelihood = LikelihoodMatrix::uniform();
  LikelihoodMatrix language_likelihood = LikelihoodMatrix::uniform();
};

//! The test images of `dataset`, each made by `image_of(index, y_V)`, with their usable words
//! filled in. UsageError (naming `purpose`) when the vision cache lacks a test image's estimate.
template <class Image, class MakeImage>
TestImages<Image> test_images(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language,
                              std::string_view purpose, MakeImage image_of);

//! y_L of image `image`'s usable keywords (those the language cache classified), in dataset order.
std::vector<int> usable_word_estimates(const Dataset& dataset, const LanguageCache& language, std::size_t image);

//! The dataset indices of the test images, checked to have a vision estimate (for `purpose`).
std::vector<std::size_t> test_images_with_vision(const Dataset& dataset, const VisionCache& vision,
                                                 std::string_view purpose);

template <class Image, class MakeImage>
TestImages<Image> test_images(const Dataset& dataset, const VisionCache& vision, const LanguageCache& language,
                              std::string_view purpose, MakeImage image_of) {
  TestImages<Image> inputs;
  inputs.vision_likelihood = vision.likelihood.mean;
  inputs.language_likelihood = language.likelihood.mean;
  for (std::size_t i : test_images_with_vision(dataset, vision, purpose)) {
    Image image = image_of(i, vision.prediction[i]);
    image.words = usable_word_estimates(dataset, language, i);
    inputs.images.push_back(std::move(image));
  }
  return inputs;
}

} // namespace hazsim
