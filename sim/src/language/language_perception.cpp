#include "hazsim/language/language_perception.hpp"

#include "hazsim/core/version.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/parallel_tasks.hpp"

#include <libsvm/svm.h>
#include <linear.h>
#include <nlohmann/json.hpp>

#include <chrono>

namespace hazsim {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::ordered_json settings_json(const LanguagePerceptionSettings& settings) {
  nlohmann::ordered_json json;
  json["model"] = settings.model;
  json["folds"] = settings.folds;
  json["truth"] = std::string(truth_name(settings.truth));
  json["trained_on"] = settings.trained_on();
  json["seed"] = settings.seed;
  return json;
}

nlohmann::ordered_json counts_json(const LanguageTuples& tuples) {
  nlohmann::ordered_json json;
  for (Split split : {Split::train, Split::val, Split::test}) {
    const LanguageSplitCounts& counts = tuples.counts[static_cast<std::size_t>(split)];
    json[std::string(split_name(split))] = {{"tuples", counts.tuples},
                                            {"single_word", counts.single_word},
                                            {"out_of_vocabulary", counts.out_of_vocabulary},
                                            {"used", counts.used}};
  }
  return json;
}

// The final model's level and probabilities for every tuple that has a feature, one prediction
// per distinct text.
void predict_every_tuple(const Classifier& model, const KeywordFeatures& features, LanguageCache& cache) {
  std::vector<std::uint32_t> texts;
  for (std::uint32_t t = 0; t < features.texts.size(); ++t) {
    if (features.text_kind[t] != KeywordKind::out_of_vocabulary) {
      texts.push_back(t);
    }
  }
  FeatureMatrix rows(static_cast<Eigen::Index>(texts.size()), features.dimensions);
  for (std::size_t r = 0; r < texts.size(); ++r) {
    rows.row(static_cast<Eigen::Index>(r)) = features.text_vectors.row(texts[r]);
  }
  const std::vector<int> levels = model.predict(rows);
  const std::vector<DangerPmf> pmfs = model.predict_probabilities(rows);
  std::vector<std::int8_t> level_of_text(features.texts.size(), 0);
  std::vector<DangerPmf> pmf_of_text(features.texts.size(), DangerPmf{});
  for (std::size_t r = 0; r < texts.size(); ++r) {
    level_of_text[texts[r]] = static_cast<std::int8_t>(levels[r]);
    pmf_of_text[texts[r]] = pmfs[r];
  }
  for (std::size_t tuple = 0; tuple < features.text_of_tuple.size(); ++tuple) {
    const std::uint32_t text = features.text_of_tuple[tuple];
    cache.kind.push_back(features.text_kind[text]);
    cache.prediction.push_back(level_of_text[text]);
    cache.probabilities.push_back(pmf_of_text[text]);
    cache.text.push_back(features.texts[text]);
  }
}

// The fold models' estimates of the tuples they held out, for fitting anything else on train+val
// without letting a tuple's own fold model judge it.
void record_out_of_fold(const Dataset& dataset, std::span<const std::size_t> pooled,
                        const CrossValidatedLikelihood& likelihood, LanguageCache& cache) {
  cache.cv_prediction.assign(cache.kind.size(), 0);
  cache.cv_fold.assign(cache.kind.size(), -1);
  for (std::size_t item = 0; item < pooled.size(); ++item) {
    const std::size_t tuple = pooled[item];
    const std::uint32_t scene = dataset.images()[dataset.keywords()[tuple].image].scene_index;
    cache.cv_prediction[tuple] = static_cast<std::int8_t>(likelihood.held_out_prediction[item]);
    cache.cv_fold[tuple] = likelihood.folds.fold_of_scene[scene];
  }
}

} // namespace

std::string language_inputs_key(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                const LanguagePerceptionSettings& settings) {
  nlohmann::ordered_json json;
  json["content"] = std::string(LanguageCache::kFiletype) + " " + std::to_string(LanguageCache::kVersion);
  json["revision"] = kLanguagePerceptionRevision;
  json["dataset_sha256"] = dataset_sha256;
  json["embeddings_sha256"] = embeddings_sha256;
  json["settings"] = settings_json(settings);
  json["libsvm"] = LIBSVM_VERSION;
  json["liblinear"] = LIBLINEAR_VERSION;
  return sha256_bytes(json.dump());
}

LanguageCache build_language_cache(const Dataset& dataset, const EmbeddingStore& store,
                                   const LanguagePerceptionSettings& settings, const std::string& git_revision,
                                   LanguageBuildTimes* times) {
  const auto start = std::chrono::steady_clock::now();
  const KeywordFeatures features = keyword_features(dataset, store);
  const LanguageTuples tuples = language_tuples(dataset, features);
  const std::vector<std::size_t> pooled = tuples.of({Split::train, Split::val});
  const std::vector<std::size_t> final_training =
      settings.train_on_validation ? pooled : tuples.of({Split::train});

  ClassifierSettings classifier_settings;
  classifier_settings.svm_cache_mb = settings.svm_cache_mb;
  classifier_settings.seed = settings.seed;
  classifier_settings.probabilities = true;
  std::shared_ptr<Classifier> final_model = make_classifier(settings.model, classifier_settings);
  const LanguageLikelihoodSettings likelihood_settings{settings.model, settings.folds, settings.truth,
                                                       classifier_settings};
  CrossValidatedLikelihood likelihood;
  LanguageBuildTimes measured;
  // The final fit (libsvm's probability calibration runs on one thread) and the folds are
  // independent: as two tasks, the folds' own tasks fill the other thread meanwhile.
  run_tasks(2, [&](std::size_t task) {
    const auto task_start = std::chrono::steady_clock::now();
    if (task == 0) {
      final_model->fit(tuple_features(features, final_training), tuple_ratings(dataset, final_training));
      measured.final_model = seconds_since(task_start);
    } else {
      likelihood = language_likelihood(dataset, features, pooled, likelihood_settings);
      measured.likelihood = seconds_since(task_start);
    }
  });

  LanguageCache cache;
  predict_every_tuple(*final_model, features, cache);
  cache.likelihood = stored_likelihood(likelihood, std::string(truth_name(settings.truth)));
  record_out_of_fold(dataset, pooled, likelihood, cache);
  cache.model = final_model->name();
  cache.model_parameters = final_model->parameters_json();
  cache.trained_on = settings.trained_on();
  cache.classifier = final_model;
  nlohmann::ordered_json build = settings_json(settings);
  build["tuple_counts"] = counts_json(tuples);
  build["final_model_tuples"] = final_training.size();
  build["likelihood_tuples"] = pooled.size();
  cache.build_settings = build.dump();
  cache.provenance.dataset_sha256 = dataset.source_sha256();
  cache.provenance.embeddings_sha256 = store.source().sha256;
  cache.provenance.git_revision = git_revision;
  cache.provenance.inputs_key = language_inputs_key(dataset.source_sha256(), store.source().sha256, settings);
  measured.total = seconds_since(start);
  if (times != nullptr) {
    *times = measured;
  }
  return cache;
}

std::array<LanguageSplitCounts, kSplitCount> recorded_split_counts(const LanguageCache& cache) {
  std::array<LanguageSplitCounts, kSplitCount> counts{};
  const nlohmann::json build = nlohmann::json::parse(cache.build_settings, nullptr, false);
  if (build.is_discarded() || !build.contains("tuple_counts")) {
    return counts;
  }
  for (Split split : {Split::train, Split::val, Split::test}) {
    const auto& recorded = build["tuple_counts"][std::string(split_name(split))];
    LanguageSplitCounts& c = counts[static_cast<std::size_t>(split)];
    c.tuples = recorded.value("tuples", std::size_t{0});
    c.single_word = recorded.value("single_word", std::size_t{0});
    c.out_of_vocabulary = recorded.value("out_of_vocabulary", std::size_t{0});
    c.used = recorded.value("used", std::size_t{0});
  }
  return counts;
}

std::string embedding_source_sha256(const std::filesystem::path& store_file) {
  const auto source = EmbeddingStore::recorded_source(store_file);
  if (!source) {
    throw InputError(store_file.string(), "", "not a readable hazsim embedding store (run `make setup` or "
                                              "`hazsim data embeddings`)");
  }
  return source->sha256;
}

Derived<LanguageCache> reuse_or_build_language_cache(const Dataset& dataset, const std::filesystem::path& store_file,
                                                     const LanguagePerceptionSettings& settings,
                                                     const std::filesystem::path& output, bool force,
                                                     LanguageBuildTimes* times) {
  const std::string key = language_inputs_key(dataset.source_sha256(), embedding_source_sha256(store_file), settings);
  return reuse_or_build(
      output, {LanguageCache::kFiletype, LanguageCache::kVersion}, key, force,
      [&](const std::filesystem::path& file) { return LanguageCache::load(file, dataset.keywords().size()); },
      [&] {
        const EmbeddingStore store = EmbeddingStore::load(store_file);
        return build_language_cache(dataset, store, settings, std::string(build_info().git_revision), times);
      },
      [](const LanguageCache& cache, const std::filesystem::path& file) { cache.save(file); });
}

LanguageCache load_current_language_cache(const std::filesystem::path& cache_file, const Dataset& dataset,
                                          const std::filesystem::path& store_file) {
  if (!std::filesystem::exists(cache_file)) {
    throw UsageError("no language cache at " + cache_file.string() + ": run `hazsim perceive language` first");
  }
  LanguageCache cache = LanguageCache::load(cache_file, dataset.keywords().size());
  if (!cache.classifier) {
    throw InputError(cache_file.string(), "/model", "holds no fitted model: rebuild with `hazsim perceive language --force`");
  }
  if (cache.provenance.embeddings_sha256 != embedding_source_sha256(store_file) ||
      cache.provenance.dataset_sha256 != dataset.source_sha256()) {
    throw InputError(cache_file.string(), "provenance", "built from another dataset or other word vectors than "
                                                        "the current ones (stale): run `hazsim perceive language`");
  }
  return cache;
}

} // namespace hazsim
