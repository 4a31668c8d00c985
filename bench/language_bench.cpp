// Language perception on the real data: the whole Table II (8 models fitted on train, scored on
// test; SVM-linear by liblinear, the table's default, then by libsvm, as before), the 9-fold SVM-rbf likelihood, the cache build (likelihood and final model with
// probabilities, concurrently) and, for one SVM-rbf fit, the effect of libsvm's kernel cache.
// One iteration each: these take tens of seconds to minutes. Counters give each model's seconds.

#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/language/language_likelihood.hpp"
#include "hazsim/language/language_perception.hpp"
#include "hazsim/tables/language_table.hpp"
#include "hazsim/core/paths.hpp"

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

namespace {

using namespace hazsim;

struct RealData {
  Dataset dataset;
  EmbeddingStore store;
  KeywordFeatures features;
  LanguageTuples tuples;
};

// Loaded once, on first use; nothing when the set-up has not prepared the data.
const RealData* real_data() {
  static const std::unique_ptr<RealData> data = []() -> std::unique_ptr<RealData> {
    if (!std::filesystem::exists(paths::default_dataset_file()) ||
        !std::filesystem::exists(paths::default_embedding_store())) {
      return nullptr;
    }
    auto loaded = std::make_unique<RealData>();
    loaded->dataset = Dataset::load(paths::default_dataset_file());
    loaded->store = EmbeddingStore::load(paths::default_embedding_store());
    loaded->features = keyword_features(loaded->dataset, loaded->store);
    loaded->tuples = language_tuples(loaded->dataset, loaded->features);
    return loaded;
  }();
  return data.get();
}

ClassifierSettings bench_settings(double cache_mb = kDefaultSvmCacheMb) {
  ClassifierSettings settings;
  settings.svm_cache_mb = cache_mb;
  return settings;
}

// Argument: 0 = SVM-linear by liblinear (the table's default), 1 = by libsvm.
void BM_LanguageTable(benchmark::State& state) {
  const RealData* data = real_data();
  if (data == nullptr) {
    state.SkipWithError("real data missing: run `make setup`");
    return;
  }
  ClassifierSettings settings = bench_settings();
  settings.linear_svm_solver = state.range(0) == 0 ? LinearSvmSolver::liblinear : LinearSvmSolver::libsvm;
  state.SetLabel(std::string(linear_svm_solver_name(settings.linear_svm_solver)));
  std::vector<LanguageTableRow> rows;
  for (auto _ : state) {
    rows = measure_language_table(data->dataset, data->features, data->tuples, table_model_names(), settings);
  }
  for (const LanguageTableRow& row : rows) {
    state.counters[row.model + "_s"] = row.seconds;
    if (row.model == "SVM-linear") {
      state.counters["SVM-linear_top1"] = 100 * row.metrics.top1;
      state.counters["SVM-linear_rmse"] = row.metrics.rmse;
      state.counters["SVM-linear_off1"] = 100 * row.metrics.off_by_one;
    }
  }
  state.counters["SVM-rbf_top1"] = 100 * rows.back().metrics.top1;
}
BENCHMARK(BM_LanguageTable)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_LanguageLikelihood9Fold(benchmark::State& state) {
  const RealData* data = real_data();
  if (data == nullptr) {
    state.SkipWithError("real data missing: run `make setup`");
    return;
  }
  const std::vector<std::size_t> pooled = data->tuples.of({Split::train, Split::val});
  LanguageLikelihoodSettings settings;
  settings.classifier = bench_settings();
  for (auto _ : state) {
    benchmark::DoNotOptimize(language_likelihood(data->dataset, data->features, pooled, settings).mean(1, 1));
  }
}
BENCHMARK(BM_LanguageLikelihood9Fold)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

void BM_LanguageCacheBuild(benchmark::State& state) {
  const RealData* data = real_data();
  if (data == nullptr) {
    state.SkipWithError("real data missing: run `make setup`");
    return;
  }
  LanguageBuildTimes times;
  for (auto _ : state) {
    benchmark::DoNotOptimize(build_language_cache(data->dataset, data->store, {}, "bench", &times).prediction.size());
  }
  state.counters["likelihood_s"] = times.likelihood;
  state.counters["final_model_s"] = times.final_model;
}
BENCHMARK(BM_LanguageCacheBuild)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// One SVM-rbf fit on the train tuples with libsvm's kernel cache of state.range(0) MB.
void BM_SvmRbfFitByKernelCache(benchmark::State& state) {
  const RealData* data = real_data();
  if (data == nullptr) {
    state.SkipWithError("real data missing: run `make setup`");
    return;
  }
  const std::vector<std::size_t> train = data->tuples.of({Split::train});
  const FeatureMatrix features = tuple_features(data->features, train);
  const std::vector<int> ratings = tuple_ratings(data->dataset, train);
  for (auto _ : state) {
    const auto model = make_classifier("SVM-rbf", bench_settings(static_cast<double>(state.range(0))));
    model->fit(features, ratings);
  }
}
BENCHMARK(BM_SvmRbfFitByKernelCache)->Arg(5)->Arg(20)->Arg(200)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

} // namespace
