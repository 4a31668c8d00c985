// `hazsim perceive language`: the language perception cache (word classifier, its prediction for
// every keyword tuple, the cross-validated likelihood l_L) and, with `--table`, Table II.
// `hazsim perceive word W…`: the cached model's danger estimate for words.

#include "commands.hpp"

#include "hazsim/data/dataset.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/data/keyword_text.hpp"
#include "hazsim/language/language_perception.hpp"
#include "hazsim/tables/language_table.hpp"
#include "hazsim/perception/likelihood_report.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/core/version.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <chrono>
#include <memory>

namespace hazsim::cli {
namespace {

struct LanguageOptions {
  bool table = false;
  std::string model = "SVM-rbf";
  int folds = 9;
  std::string truth = "mode";
  std::string train_on = "train";
  std::uint64_t seed = 1;
  double svm_cache_mb = kDefaultSvmCacheMb;
  std::string linear_solver{linear_svm_solver_name(kTableLinearSvmSolver)};
  std::string dataset;
  std::string store;
  std::string output;
  bool force = false;
};

void print_counts(const std::array<LanguageSplitCounts, kSplitCount>& counts) {
  fmt::print("training tuples (W, eta): single-word keywords with a GloVe vector\n");
  fmt::print("  {:<6}{:>8}{:>13}{:>24}{:>8}\n", "split", "tuples", "single word", "not in GloVe (dropped)", "used");
  for (Split split : {Split::train, Split::val, Split::test}) {
    const LanguageSplitCounts& c = counts[static_cast<std::size_t>(split)];
    fmt::print("  {:<6}{:>8}{:>13}{:>24}{:>8}\n", split_name(split), c.tuples, c.single_word, c.out_of_vocabulary,
               c.used);
  }
}

void run_table(const LanguageOptions& options, const std::filesystem::path& dataset_file,
               const std::filesystem::path& store_file) {
  ClassifierSettings settings;
  settings.svm_cache_mb = options.svm_cache_mb;
  settings.seed = options.seed;
  settings.linear_svm_solver = parse_linear_svm_solver(options.linear_solver);
  const auto started = std::chrono::steady_clock::now();
  const Derived<LanguageTable> build =
      reuse_or_build_language_table(Dataset::load(dataset_file), store_file, table_model_names(), settings,
                                    paths::perception_directory(), options.force);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const LanguageTableFiles files = language_table_files(paths::perception_directory());
  const LanguageTable& table = build.content;
  if (!build.rebuilt) {
    fmt::print("language table: {} up to date (inputs key {})\n", files.file.string(),
               table.provenance.inputs_key.substr(0, 12));
  }
  print_counts(table.counts);
  fmt::print("\nTable II: fitted on the {} train tuples, evaluated on the {} test tuples against their ratings eta\n",
             table.counts[0].used, table.counts[2].used);
  fmt::print("{}", language_table_text(table.rows));
  if (build.rebuilt) {
    fmt::print("wrote {}, language_table.csv and language_table.md ({:.1f} s, {} threads)\n", files.file.string(),
               seconds, available_threads());
  } else {
    fmt::print("wrote {} and language_table.md from it\n", files.csv.string());
  }
}

LanguagePerceptionSettings settings_of(const LanguageOptions& options) {
  LanguagePerceptionSettings settings;
  settings.model = options.model;
  make_classifier(settings.model); // an unknown model is reported before any work
  settings.folds = options.folds;
  const auto truth = parse_truth(options.truth);
  if (!truth) {
    throw UsageError("--truth must be 'mode' or 'rating', not '" + options.truth + "'");
  }
  settings.truth = *truth;
  if (options.train_on != "train" && options.train_on != "train+val") {
    throw UsageError("--train-on must be 'train' or 'train+val', not '" + options.train_on + "'");
  }
  settings.train_on_validation = options.train_on == "train+val";
  settings.seed = options.seed;
  settings.svm_cache_mb = options.svm_cache_mb;
  return settings;
}

void print_cache_summary(const LanguageCache& cache) {
  std::size_t usable = 0;
  std::array<std::size_t, kDangerLevels> by_level{};
  for (std::size_t k = 0; k < cache.kind.size(); ++k) {
    if (cache.usable(k)) {
      ++usable;
      ++by_level[static_cast<std::size_t>(cache.prediction[k] - 1)];
    }
  }
  fmt::print("final model {} trained on {}; {} of {} keyword tuples usable (single words with a prediction); "
             "predicted levels 1..5: {} {} {} {} {}\n",
             cache.model, cache.trained_on, usable, cache.kind.size(), by_level[0], by_level[1], by_level[2],
             by_level[3], by_level[4]);
  fmt::print("language likelihood l_L(y | D), {}-fold over the scenes of train+val, D = {}:\n{}",
             cache.likelihood.per_fold.size(), cache.likelihood.truth, likelihood_text(cache.likelihood.mean));
}

void run_cache(const LanguageOptions& options, const std::filesystem::path& dataset_file,
               const std::filesystem::path& store_file) {
  const LanguagePerceptionSettings settings = settings_of(options);
  const std::filesystem::path output =
      options.output.empty() ? paths::default_language_cache() : std::filesystem::path(options.output);
  const Dataset dataset = Dataset::load(dataset_file);
  LanguageBuildTimes times;
  const Derived<LanguageCache> build =
      reuse_or_build_language_cache(dataset, store_file, settings, output, options.force, &times);
  if (!build.rebuilt) {
    fmt::print("language cache: {} up to date (inputs key {})\n", output.string(),
               build.content.provenance.inputs_key.substr(0, 12));
  } else {
    // Printed only once the cache is saved, so that a refused request prints nothing on stdout.
    print_counts(recorded_split_counts(build.content));
    fmt::print("language cache: {} built in {:.1f} s ({}-fold likelihood {:.1f} s, final model with probabilities "
               "{:.1f} s, concurrently; {} threads)\n",
               output.string(), times.total, settings.folds, times.likelihood, times.final_model, available_threads());
  }
  print_cache_summary(build.content);
}

void add_language(CLI::App& perceive) {
  auto options = std::make_shared<LanguageOptions>();
  auto* command = perceive.add_subcommand(
      "language", "Build the language perception cache (rebuilt only when an input or a parameter changes); "
                  "--table measures Table II instead");
  auto* table = command->add_flag("--table", options->table,
                    "fit the 8 Table II models on train, evaluate on test, print the table and write "
                    "language_table.h5/.csv/.md to the perception directory (reused while its inputs are unchanged)");
  command->add_option("--model", options->model, "the cache's classifier (1-NN, 3-NN, 5-NN, 11-NN, LR, SVM-linear, "
                                                 "SVM-poly, SVM-rbf)")
      ->capture_default_str();
  command->add_option("--folds", options->folds, "K of the cross-validated likelihood")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  command->add_option("--truth", options->truth, "the likelihood's true level: 'mode' (the image's ground truth) or "
                                                 "'rating' (the annotator's eta)")
      ->capture_default_str();
  command->add_option("--train-on", options->train_on, "tuples that train the final model: 'train' or 'train+val'")
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the models' randomness: the order of k-NN's equidistant tuples, libsvm's probability calibration")->capture_default_str();
  command->add_option("--svm-cache-mb", options->svm_cache_mb, "libsvm kernel cache per binary problem (speed only)")
      ->check(CLI::Range(1.0, 100000.0))
      ->capture_default_str();
  command->add_option("--linear-solver", options->linear_solver,
                      "with --table: who solves the SVM-linear row, 'liblinear' (-s 3, one-vs-one) or 'libsvm' "
                      "(C-SVC, linear kernel; the language cache's SVM-linear is always libsvm's)")
      ->check(CLI::IsMember({"liblinear", "libsvm"}))
      ->needs(table)
      ->capture_default_str();
  command->add_option("--dataset", options->dataset, "dataset file (default: dataset.h5 in the cache)");
  command->add_option("--store", options->store, "embedding store (default: glove.6B.100d.h5 in the cache)");
  command->add_option("--out", options->output, "cache file (default: <results>/perception/language_cache.h5)");
  command->add_flag("--force", options->force, "rebuild the cache (with --table: measure the table) even when it is "
                                                "up to date");
  command->callback([options] {
    const std::filesystem::path dataset_file = paths::dataset_file(options->dataset);
    const std::filesystem::path store_file = paths::embedding_store(options->store);
    if (options->table) {
      run_table(*options, dataset_file, store_file);
    } else {
      run_cache(*options, dataset_file, store_file);
    }
  });
}

struct WordOptions {
  std::vector<std::string> words;
  std::string cache;
  std::string dataset;
  std::string store;
};

void run_words(const WordOptions& options) {
  const std::filesystem::path store_file = paths::embedding_store(options.store);
  const std::filesystem::path cache_file =
      options.cache.empty() ? paths::default_language_cache() : std::filesystem::path(options.cache);
  const LanguageCache cache =
      load_current_language_cache(cache_file, Dataset::load(paths::dataset_file(options.dataset)), store_file);
  const EmbeddingStore store = EmbeddingStore::load(store_file);
  FeatureMatrix features(static_cast<Eigen::Index>(options.words.size()), store.dimensions());
  std::vector<std::string> labels;
  for (std::size_t w = 0; w < options.words.size(); ++w) {
    const std::string normalized = normalize_keyword(options.words[w]);
    const TextFeature feature = text_feature(normalized, store);
    if (feature.kind == KeywordKind::out_of_vocabulary) {
      throw UsageError("unknown word '" + options.words[w] + "': not in the GloVe vocabulary (" +
                       std::to_string(store.size()) + " lower-case words)");
    }
    for (std::size_t j = 0; j < feature.vector.size(); ++j) {
      features(static_cast<Eigen::Index>(w), static_cast<Eigen::Index>(j)) = feature.vector[j];
    }
    labels.push_back(feature.kind == KeywordKind::multi_word ? normalized + " (mean of its words)" : normalized);
  }
  const std::vector<int> levels = cache.classifier->predict(features);
  const std::vector<DangerPmf> pmfs = cache.classifier->predict_probabilities(features);
  std::size_t width = 6;
  for (const std::string& label : labels) {
    width = std::max(width, label.size() + 2);
  }
  fmt::print("{} trained on {} (language cache)\n", cache.model, cache.trained_on);
  fmt::print("{:<{}}{:>6}   {:>6}{:>6}{:>6}{:>6}{:>6}\n", "word", width, "danger", "p(1)", "p(2)", "p(3)", "p(4)", "p(5)");
  for (std::size_t w = 0; w < labels.size(); ++w) {
    fmt::print("{:<{}}{:>6}   {:6.3f}{:6.3f}{:6.3f}{:6.3f}{:6.3f}\n", labels[w], width, levels[w], pmfs[w][0],
               pmfs[w][1], pmfs[w][2], pmfs[w][3], pmfs[w][4]);
  }
}

void add_word(CLI::App& perceive) {
  auto options = std::make_shared<WordOptions>();
  auto* command = perceive.add_subcommand("word", "Print the cached language model's danger level and class "
                                                  "probabilities for words (an unknown word: exit status 2)");
  command->add_option("words", options->words, "words (a quoted phrase is the mean of its words' vectors)")->required();
  command->add_option("--cache", options->cache, "language cache (default: <results>/perception/language_cache.h5)");
  command->add_option("--dataset", options->dataset, "dataset file (default: dataset.h5 in the cache)");
  command->add_option("--store", options->store, "embedding store (default: glove.6B.100d.h5 in the cache)");
  command->callback([options] { run_words(*options); });
}

} // namespace

void add_perceive_language_commands(CLI::App& perceive) {
  add_language(perceive);
  add_word(perceive);
}

} // namespace hazsim::cli
