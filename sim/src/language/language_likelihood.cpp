#include "hazsim/language/language_likelihood.hpp"


namespace hazsim {

CrossValidatedLikelihood language_likelihood(const Dataset& dataset, const KeywordFeatures& features,
                                             std::span<const std::size_t> tuples,
                                             const LanguageLikelihoodSettings& settings) {
  std::vector<std::uint32_t> scene_of_item;
  scene_of_item.reserve(tuples.size());
  for (std::size_t t : tuples) {
    scene_of_item.push_back(dataset.images()[dataset.keywords()[t].image].scene_index);
  }
  const std::vector<int> truth = settings.truth == LikelihoodTruth::mode ? tuple_image_modes(dataset, tuples)
                                                                         : tuple_ratings(dataset, tuples);
  ClassifierSettings classifier_settings = settings.classifier;
  classifier_settings.probabilities = false;
  make_classifier(settings.model, classifier_settings); // an unknown model fails here, before any fold
  return cross_validate_likelihood(
      scene_of_item, dataset.scenes().size(), truth, settings.folds,
      [&](std::span<const std::size_t> training, std::span<const std::size_t> held_out) {
        std::vector<std::size_t> training_tuples, held_out_tuples;
        for (std::size_t item : training) {
          training_tuples.push_back(tuples[item]);
        }
        for (std::size_t item : held_out) {
          held_out_tuples.push_back(tuples[item]);
        }
        const auto model = make_classifier(settings.model, classifier_settings);
        model->fit(tuple_features(features, training_tuples), tuple_ratings(dataset, training_tuples));
        return predict_tuples(*model, features, held_out_tuples);
      });
}

} // namespace hazsim
