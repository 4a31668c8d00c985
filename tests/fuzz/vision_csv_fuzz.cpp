// CNN outputs imported as CSV (`hazsim perceive vision --import`), against a three-image dataset.
#include "fuzz_support.hpp"

#include "hazsim/dataset.hpp"
#include "hazsim/vision_import.hpp"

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

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hazsim::Dataset dataset = three_images();
  hazsim::fuzz::expect_clean([&] { hazsim::parse_vision_outputs(hazsim::fuzz::as_text(data, size), "fuzz.csv", dataset); });
  return 0;
}
