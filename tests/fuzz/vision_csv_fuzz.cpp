// CNN outputs imported as CSV (`hazsim perceive vision --import`), against a three-image dataset.
// An accepted import must hold what the vision cache will store and check on load: per image a
// level 0..5, a confidence that is all zero without a prediction and otherwise a PMF (finite,
// non-negative, summing to 1 within 1e-9) whose most confident level is the prediction.
#include "fuzz_support.hpp"

#include "hazsim/data/dataset.hpp"
#include "hazsim/vision/vision_import.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace {

hazsim::Dataset three_images() {
  std::vector<hazsim::Image> images;
  for (int k = 0; k < 3; ++k) {
    hazsim::Image image;
    image.movie = "m";
    image.scene = "s";
    image.key = std::to_string(k);
    image.img_path = "test/m/s/img" + std::to_string(k) + ".png";
    image.split = hazsim::Split::test;
    image.votes = {1, 2, 9, 2, 1};
    image.mode = 3;
    images.push_back(image);
  }
  return hazsim::Dataset::from_records(std::move(images), {}, "fuzz", "fuzz");
}

void require(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "vision import invariant violated: %s\n", what);
    std::abort();
  }
}

void check_accepted(const hazsim::ImportedVisionOutputs& outputs, std::size_t images) {
  require(outputs.prediction.size() == images && outputs.confidence.size() == images, "one entry per image");
  std::size_t predicted = 0;
  for (std::size_t i = 0; i < images; ++i) {
    const int level = outputs.prediction[i];
    double total = 0;
    for (double c : outputs.confidence[i]) {
      require(std::isfinite(c) && c >= 0, "confidences are finite and non-negative");
      total += c;
    }
    if (level == 0) {
      require(total == 0, "an image without a row has zero confidences");
      continue;
    }
    ++predicted;
    require(hazsim::is_danger_level(level), "a prediction is a level 1..5");
    require(std::abs(total - 1.0) <= 1e-9, "confidences sum to 1 within 1e-9");
    for (std::size_t d = 0; d < outputs.confidence[i].size(); ++d) {
      require(outputs.confidence[i][d] <= outputs.confidence[i][static_cast<std::size_t>(level - 1)],
              "the prediction is the most confident level");
    }
  }
  require(predicted == outputs.rows && predicted > 0, "one prediction per row, at least one row");
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hazsim::Dataset dataset = three_images();
  hazsim::fuzz::expect_clean([&] {
    check_accepted(hazsim::parse_vision_outputs(hazsim::fuzz::as_text(data, size), "fuzz.csv", dataset),
                   dataset.images().size());
  });
  return 0;
}
