// How long the prepared inputs take to load (the embedding store's target: under 1 s).

#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/core/paths.hpp"

#include <benchmark/benchmark.h>

namespace {

void BM_LoadEmbeddingStore(benchmark::State& state) {
  for (auto _ : state) {
    const hazsim::EmbeddingStore store = hazsim::EmbeddingStore::load(hazsim::paths::default_embedding_store());
    benchmark::DoNotOptimize(store.size());
  }
}
BENCHMARK(BM_LoadEmbeddingStore)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_LoadDataset(benchmark::State& state) {
  for (auto _ : state) {
    const hazsim::Dataset dataset = hazsim::Dataset::load(hazsim::paths::default_dataset_file());
    benchmark::DoNotOptimize(dataset.images().size());
  }
}
BENCHMARK(BM_LoadDataset)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace
