#include "hazsim/tables/language_table.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/hash.hpp"
#include "hazsim/core/parallel_tasks.hpp"
#include "hazsim/core/version.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/language/language_perception.hpp"
#include "hazsim/tables/language_table_file.hpp"
#include "hazsim/tables/paper_tables.hpp"

#include <fmt/format.h>
#include <libsvm/svm.h>
#include <linear.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <optional>

namespace hazsim {
namespace {

// The SVMs take longest (the linear kernel most): starting them first balances the threads.
int expected_cost(std::string_view model) {
  if (model == "SVM-linear") {
    return 3;
  }
  if (model.starts_with("SVM-")) {
    return 2;
  }
  return model == "LR" ? 1 : 0;
}

} // namespace

std::vector<LanguageTableRow> measure_language_table(const Dataset& dataset, const KeywordFeatures& features,
                                                     const LanguageTuples& tuples,
                                                     std::span<const std::string> models,
                                                     const ClassifierSettings& settings) {
  ClassifierSettings table_settings = settings;
  table_settings.probabilities = false; // the table needs levels only
  std::vector<std::unique_ptr<Classifier>> classifiers;
  for (const std::string& model : models) {
    classifiers.push_back(make_classifier(model, table_settings)); // unknown names fail before any fit
  }
  const std::vector<std::size_t> train = tuples.of({Split::train});
  const std::vector<std::size_t> test = tuples.of({Split::test});
  const FeatureMatrix train_features = tuple_features(features, train);
  const std::vector<int> train_ratings = tuple_ratings(dataset, train);
  const std::vector<int> test_ratings = tuple_ratings(dataset, test);

  std::vector<std::size_t> start_order(models.size());
  for (std::size_t i = 0; i < start_order.size(); ++i) {
    start_order[i] = i;
  }
  std::stable_sort(start_order.begin(), start_order.end(), [&](std::size_t a, std::size_t b) {
    return expected_cost(models[a]) > expected_cost(models[b]);
  });
  std::vector<LanguageTableRow> rows(models.size());
  run_tasks(models.size(), [&](std::size_t task) {
    const std::size_t m = start_order[task];
    const auto start = std::chrono::steady_clock::now();
    classifiers[m]->fit(train_features, train_ratings);
    const std::vector<int> predicted = predict_tuples(*classifiers[m], features, test);
    rows[m].model = models[m];
    rows[m].solver = classifiers[m]->solver();
    rows[m].metrics = danger_metrics(predicted, test_ratings);
    rows[m].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  return rows;
}

std::string language_table_inputs(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                  std::span<const std::string> models, const ClassifierSettings& settings) {
  ClassifierSettings table_settings = settings;
  table_settings.probabilities = false; // as measure_language_table fits them
  nlohmann::ordered_json json;
  json["content"] = fmt::format("{} {}", kLanguageTableFiletype, kLanguageTableVersion);
  json["hazsim"] = std::string(build_info().version);
  json["revision"] = kLanguagePerceptionRevision;
  json["dataset_sha256"] = dataset_sha256;
  json["embeddings_sha256"] = embeddings_sha256;
  json["fit"] = "train tuples";
  json["score"] = "test tuples against their ratings";
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const std::string& model : models) {
    // An unfitted model's parameters: its hyperparameters and the settings it was made with.
    list.push_back({{"name", model},
                    {"parameters", nlohmann::ordered_json::parse(make_classifier(model, table_settings)->parameters_json())}});
  }
  json["models"] = list;
  // svm_cache_mb is left out: it changes the time a fit takes, never its result.
  json["classifier"] = {{"seed", table_settings.seed},
                        {"probabilities", table_settings.probabilities},
                        {"linear_svm_solver", std::string(linear_svm_solver_name(table_settings.linear_svm_solver))}};
  json["libsvm"] = LIBSVM_VERSION;
  json["liblinear"] = LIBLINEAR_VERSION;
  return json.dump();
}

std::string language_table_inputs_key(const std::string& dataset_sha256, const std::string& embeddings_sha256,
                                      std::span<const std::string> models, const ClassifierSettings& settings) {
  return sha256_bytes(language_table_inputs(dataset_sha256, embeddings_sha256, models, settings));
}

namespace {

} // namespace

LanguageTableFiles language_table_files(const std::filesystem::path& directory) {
  return {directory / "language_table.h5", directory / "language_table.csv", directory / "language_table.md"};
}

Derived<LanguageTable> reuse_or_build_language_table(const Dataset& dataset, const std::filesystem::path& store_file,
                                                     std::span<const std::string> models,
                                                     const ClassifierSettings& settings,
                                                     const std::filesystem::path& directory, bool force) {
  const std::string embeddings_sha256 = embedding_source_sha256(store_file);
  const std::string inputs = language_table_inputs(dataset.source_sha256(), embeddings_sha256, models, settings);
  const std::string key = sha256_bytes(inputs);
  const LanguageTableFiles files = language_table_files(directory);
  Derived<LanguageTable> built = reuse_or_build(
      files.file, {kLanguageTableFiletype, kLanguageTableVersion}, key, force, load_language_table,
      [&] {
        const EmbeddingStore store = EmbeddingStore::load(store_file);
        const KeywordFeatures features = keyword_features(dataset, store);
        const LanguageTuples tuples = language_tuples(dataset, features);
        LanguageTable table;
        table.rows = measure_language_table(dataset, features, tuples, models, settings);
        table.counts = tuples.counts;
        table.provenance =
            Provenance{dataset.source_sha256(), embeddings_sha256, std::string(build_info().git_revision), key};
        table.inputs = inputs;
        return table;
      },
      [](const LanguageTable& table, const std::filesystem::path& file) { save_language_table(file, table); });
  write_file_atomically(files.csv, language_table_csv(built.content.rows));
  write_file_atomically(files.markdown, language_table_markdown(built.content.rows));
  return built;
}

namespace {

// The paper's Table II number of a model, when the paper has that model.
std::optional<double> paper_value(const std::string& model, double PaperMetrics::*field) {
  const auto paper = find_paper_table_two_row(model);
  return paper ? std::optional<double>((*paper).*field) : std::nullopt;
}

} // namespace

ExportTable language_table_export(std::span<const LanguageTableRow> rows) {
  const auto row_of = [rows](std::size_t r) -> const LanguageTableRow& { return rows[r]; };
  ExportTable table{"language_table", rows.size(), {}, {"model"}};
  table.columns = {
      text_column("model", [row_of](std::size_t r) { return row_of(r).model; }),
      real_column("top1", [row_of](std::size_t r) { return 100 * row_of(r).metrics.top1; }).titled("top-1 %").shown(fixed(1)),
      real_column("rmse", [row_of](std::size_t r) { return row_of(r).metrics.rmse; }).titled("RMSE").shown(fixed(2)),
      real_column("off_by_1", [row_of](std::size_t r) { return 100 * row_of(r).metrics.off_by_one; })
          .titled("off-by-1 %")
          .shown(fixed(1)),
      optional_real_column("paper_top1", [row_of](std::size_t r) { return paper_value(row_of(r).model, &PaperMetrics::top1_percent); })
          .titled("paper top-1 %")
          .shown(fixed(1)),
      optional_real_column("paper_rmse", [row_of](std::size_t r) { return paper_value(row_of(r).model, &PaperMetrics::rmse); })
          .titled("paper RMSE")
          .shown(fixed(2)),
      optional_real_column("paper_off_by_1",
                           [row_of](std::size_t r) { return paper_value(row_of(r).model, &PaperMetrics::off_by_one_percent); })
          .titled("paper off-by-1 %")
          .shown(fixed(1)),
      text_column("solver", [row_of](std::size_t r) { return row_of(r).solver; }),
  };
  return table;
}

std::string language_table_csv(std::span<const LanguageTableRow> rows) { return table_csv(language_table_export(rows)); }

std::string language_table_markdown(std::span<const LanguageTableRow> rows) {
  return table_markdown(language_table_export(rows));
}

std::string language_table_text(std::span<const LanguageTableRow> rows) { return table_text(language_table_export(rows)); }

} // namespace hazsim
