#include "hazsim/language/language_cache.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/perception/pmf_table_io.hpp"

#include <stdexcept>
#include <string>

namespace hazsim {
namespace fs = std::filesystem;
namespace {

// The out-of-fold predictions, checked against the kinds and the likelihood's folds: a tuple has
// one exactly when it has a fold, and only single words (the training tuples) can have one.
void read_out_of_fold(const h5::Node& keywords, std::size_t keyword_count, LanguageCache& cache) {
  cache.cv_prediction = keywords.read_shaped<std::int8_t>("cv_prediction", {keyword_count});
  cache.cv_fold = keywords.read_shaped<std::int32_t>("cv_fold", {keyword_count});
  const auto folds = static_cast<std::int32_t>(cache.likelihood.per_fold.size());
  for (std::size_t k = 0; k < keyword_count; ++k) {
    const int level = cache.cv_prediction[k];
    const std::int32_t fold = cache.cv_fold[k];
    if (level < 0 || level > kDangerLevels) {
      keywords.fail("cv_prediction", "row " + std::to_string(k) + ": " + std::to_string(level) + " is not in 0..5");
    }
    if (level != 0 && cache.kind[k] != KeywordKind::single_word) {
      keywords.fail("cv_prediction", "row " + std::to_string(k) + ": only a single word can have an out-of-fold prediction");
    }
    if ((level == 0) != (fold == -1) || fold < -1 || fold >= folds) {
      keywords.fail("cv_fold", "row " + std::to_string(k) + ": fold " + std::to_string(fold) +
                                   " does not fit its prediction " + std::to_string(level) + " and the " +
                                   std::to_string(folds) + " folds of the likelihood");
    }
  }
}

} // namespace

void LanguageCache::save(const fs::path& path) const {
  const std::size_t rows = kind.size();
  if (prediction.size() != rows || probabilities.size() != rows || cv_prediction.size() != rows ||
      cv_fold.size() != rows || (!text.empty() && text.size() != rows)) {
    throw std::logic_error("LanguageCache::save: per-tuple vectors of different lengths");
  }
  AtomicFile output(path);
  {
    const h5::Node file = h5::Node::create_file(output.temporary_path());
    h5::stamp_layout(file, kFiletype, kVersion);
    write_provenance(file, provenance);
    file.set_attribute("build_settings", build_settings);
    const h5::Node keywords = file.create_group("keywords");
    std::vector<std::uint8_t> kinds;
    for (KeywordKind k : kind) {
      kinds.push_back(static_cast<std::uint8_t>(k));
    }
    keywords.write("kind", kinds);
    keywords.set_attribute("kind_names", "single_word,multi_word,out_of_vocabulary");
    write_estimates(keywords, "probabilities", prediction, probabilities);
    if (!text.empty()) {
      keywords.write_strings("text", text);
    }
    keywords.write("cv_prediction", cv_prediction);
    keywords.write("cv_fold", cv_fold);
    write_likelihood(file.create_group("likelihood"), likelihood);
    const h5::Node model_group = file.create_group("model");
    if (classifier) {
      classifier->save(model_group); // writes `name` and `parameters` with the model's datasets
    } else {
      model_group.set_attribute("name", model);
      model_group.set_attribute("parameters", model_parameters);
    }
    model_group.set_attribute("serialised", static_cast<std::int64_t>(classifier ? 1 : 0));
    model_group.set_attribute("trained_on", trained_on);
  }
  output.commit();
}

LanguageCache LanguageCache::load(const fs::path& path, std::size_t keyword_count) {
  const h5::Node file = h5::open_layout(path, kFiletype, kVersion);
  LanguageCache cache;
  cache.provenance = read_provenance(file);
  if (file.has_attribute("build_settings")) {
    cache.build_settings = file.string_attribute("build_settings");
  }
  const h5::Node keywords = file.group("keywords");
  const auto kinds = keywords.read_shaped<std::uint8_t>("kind", {keyword_count});
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    if (kinds[k] > static_cast<std::uint8_t>(KeywordKind::out_of_vocabulary)) {
      keywords.fail("kind", "row " + std::to_string(k) + ": unknown kind " + std::to_string(kinds[k]));
    }
    cache.kind.push_back(static_cast<KeywordKind>(kinds[k]));
  }
  read_estimates(keywords, "probabilities", keyword_count, cache.prediction, cache.probabilities);
  for (std::size_t k = 0; k < keyword_count; ++k) {
    if ((cache.kind[k] == KeywordKind::out_of_vocabulary) != (cache.prediction[k] == 0)) {
      keywords.fail("prediction", "row " + std::to_string(k) + ": a prediction must exist exactly when the word is in the vocabulary");
    }
  }
  if (keywords.has("text")) {
    cache.text = keywords.read_strings("text");
    if (cache.text.size() != keyword_count) {
      keywords.fail("text", "holds " + std::to_string(cache.text.size()) + " rows, expected " +
                                std::to_string(keyword_count));
    }
  }
  cache.likelihood = read_likelihood(file.group("likelihood"));
  read_out_of_fold(keywords, keyword_count, cache);
  const h5::Node model_group = file.group("model");
  cache.model = model_group.string_attribute("name");
  cache.model_parameters = model_group.string_attribute("parameters");
  cache.trained_on = model_group.string_attribute("trained_on");
  if (model_group.has_attribute("serialised") && model_group.int_attribute("serialised") != 0) {
    cache.classifier = load_classifier(model_group);
  }
  return cache;
}

void describe_language_cache(CacheSources& sources, const LanguageCache& cache, const std::filesystem::path& file) {
  sources.language_cache = paths::portable(file);
  sources.language_model = cache.model;
  sources.language_trained_on = cache.trained_on;
  sources.language_truth = cache.likelihood.truth;
  sources.language_inputs_key = cache.provenance.inputs_key;
}

} // namespace hazsim
