#include "hazsim/sensing/observation_model.hpp"

namespace hazsim {

ObservationModel::ObservationModel(const Dataset& dataset, const LanguageCache* language, const VisionCache* vision,
                                   std::span<const std::uint32_t> images, const FusionSettings& fusion,
                                   const FusionTempering* tempering)
    : has_vision_(vision != nullptr), has_language_(language != nullptr), fusion_(fusion), tempering_(tempering),
      start_(fusion), prior_(start_.pmf()) {
  // The floored logs of both likelihoods are taken here, once, not at every observation.
  if (vision) {
    vision_likelihood_ = vision->likelihood.mean;
    vision_logs_ = FloorLogLikelihood(vision->likelihood.mean, fusion.likelihood_floor);
  }
  if (language) {
    language_likelihood_ = language->likelihood.mean;
    language_logs_ = FloorLogLikelihood(language->likelihood.mean, fusion.likelihood_floor);
  }
  const KeywordTuple* first_keyword = dataset.keywords().data();
  for (std::uint32_t index : images) {
    const Image& source = dataset.images()[index];
    PoolImage image;
    image.dataset_index = index;
    image.truth = pmf_from_votes(source.votes);
    double cumulative = 0;
    for (int d = 0; d + 1 < kDangerLevels; ++d) {
      cumulative += image.truth[static_cast<std::size_t>(d)];
      image.cdf[static_cast<std::size_t>(d)] = cumulative;
    }
    image.mode = source.mode;
    image.vision = vision ? vision->prediction[index] : 0;
    image.words_begin = static_cast<std::uint32_t>(word_prediction_.size());
    if (language) {
      for (const KeywordTuple& tuple : dataset.keywords_of(index)) {
        const auto keyword = static_cast<std::size_t>(&tuple - first_keyword);
        if (language->usable(keyword)) {
          word_prediction_.push_back(language->prediction[keyword]);
          word_keyword_.push_back(static_cast<std::uint32_t>(keyword));
        }
      }
    }
    image.words_end = static_cast<std::uint32_t>(word_prediction_.size());
    images_.push_back(image);
  }
}

DangerPmf ObservationModel::initial_belief(const Modality& modality, std::uint32_t pool_image) const {
  const PoolImage& image = images_[pool_image];
  if (modality.kind == ModalityKind::oracle) {
    return image.truth;
  }
  if (modality.kind == ModalityKind::full_knowledge) {
    DangerPmf delta{};
    delta[static_cast<std::size_t>(image.mode - 1)] = 1.0;
    return delta;
  }
  return prior_;
}

DangerPmf ObservationModel::observe(const Modality& modality, std::uint32_t pool_image, RandomStream& words,
                                    std::vector<std::uint32_t>& scratch, ObservationDetail* detail) const {
  scratch.clear();
  if (modality.uses_language()) {
    const PoolImage& image = images_[pool_image];
    sample_without_replacement(words, image.words_end - image.words_begin, static_cast<std::uint32_t>(modality.words),
                               scratch);
  }
  return observe(modality, pool_image, scratch, detail);
}

DangerPmf ObservationModel::observe(const Modality& modality, std::uint32_t pool_image,
                                    std::span<const std::uint32_t> said, ObservationDetail* detail) const {
  const PoolImage& image = images_[pool_image];
  DangerPosterior posterior = start_; // the prior's logs, taken once
  if (modality.uses_vision() && image.vision != 0) {
    posterior.observe_logs(vision_logs_.row(image.vision));
    if (detail) {
      detail->vision = image.vision;
    }
  }
  if (modality.uses_language()) {
    if (modality.tempered() && !tempering_) {
      throw std::logic_error("ObservationModel: VLt-k needs the tempering exponents");
    }
    // VLt-k raises the k words' joint likelihood to α_k: each word's likelihood to α_k.
    const double exponent = modality.tempered() ? tempering_->alpha_for(modality.words) : 1.0;
    if (said.size() < static_cast<std::size_t>(modality.words)) {
      throw std::logic_error("ObservationModel::observe: fewer words said than the modality hears");
    }
    for (std::uint32_t pick : said.first(static_cast<std::size_t>(modality.words))) {
      const std::uint32_t at = image.words_begin + pick;
      posterior.observe_logs(language_logs_.row(word_prediction_[at]), exponent);
      if (detail) {
        detail->words.emplace_back(word_keyword_[at], word_prediction_[at]);
      }
    }
  }
  return posterior.pmf();
}

int ObservationModel::draw_danger(std::uint32_t pool_image, double u) const {
  const PoolImage& image = images_[pool_image];
  int level = 1;
  for (double bound : image.cdf) {
    level += u >= bound ? 1 : 0;
  }
  return level;
}

} // namespace hazsim
