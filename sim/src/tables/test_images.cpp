#include "hazsim/tables/test_images.hpp"

#include "hazsim/vision/vision_perception.hpp"

namespace hazsim {

std::vector<int> usable_word_estimates(const Dataset& dataset, const LanguageCache& language, std::size_t image) {
  std::vector<int> words;
  const KeywordTuple* first_keyword = dataset.keywords().data();
  for (const KeywordTuple& tuple : dataset.keywords_of(image)) {
    const auto k = static_cast<std::size_t>(&tuple - first_keyword);
    if (language.usable(k) && language.prediction[k] != 0) {
      words.push_back(language.prediction[k]);
    }
  }
  return words;
}

std::vector<std::size_t> test_images_with_vision(const Dataset& dataset, const VisionCache& vision,
                                                 std::string_view purpose) {
  std::vector<std::size_t> test = images_of_split(dataset, Split::test);
  require_vision_predictions(dataset, vision, test, purpose);
  return test;
}

} // namespace hazsim
