// `hazsim perceive tempering`: the exponents α_k of tempered fusion, fitted by K-fold on the
// train+val scenes from the vision and language caches, written to fusion_tempering.h5.

#include "commands.hpp"
#include "fusion_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/tables/fusion_caches.hpp"
#include "hazsim/fusion/prior.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/tables/tempering_build.hpp"
#include "hazsim/tables/tempering_report.hpp"

#include <fmt/format.h>

#include <memory>

namespace hazsim::cli {
namespace {

struct TemperingOptions {
  int max_words = TemperingSettings{}.max_words;
  int draws = TemperingSettings{}.draws;
  std::uint64_t seed = 1;
  FusionInputOptions inputs;
  std::string output;
  bool force = false;
};

void print_tempering(const Derived<FusionTempering>& build, const std::filesystem::path& output) {
  const FusionTempering& t = build.content;
  const CacheSources& s = t.sources;
  fmt::print("fusion tempering: {} {} (inputs key {})\n", output.string(), build.rebuilt ? "written" : "up to date",
             t.provenance.inputs_key.substr(0, 12));
  fmt::print("from the vision cache   {}: {}{}\n", s.vision_cache, s.vision_source == "surrogate" ? "SURROGATE — " : "",
             s.vision_label);
  fmt::print("     the language cache {}: {} trained on {}, l_L conditioned on {}\n", s.language_cache, s.language_model,
             s.language_trained_on, s.language_truth);
  fmt::print("fit: {}-fold over the train+val scenes (the language likelihood's folds; each fold scored with the "
             "likelihoods of the others and out-of-fold y_L), {} images with y_V and a usable word",
             t.folds, t.fit_images);
  fmt::print(" ({} without y_V and {} without a usable word left out)", t.images_without_vision,
             t.images_without_words);
  fmt::print(";\n     {} draws of words per image (seed {}), prior {}, likelihood floor {:g}, α in [{:g}, {:g}]\n",
             t.settings.draws, t.settings.seed, t.settings.prior_name, t.settings.fusion.likelihood_floor,
             t.settings.alpha_min, t.settings.alpha_max);
  fmt::print("score: mean cross-entropy −Σ_d p(d) log p_α(d | y_V, k words) against each image's vote PMF p\n\n");
  fmt::print("{}", table_text(tempering_table(t)));
  if (t.max_words() < t.settings.max_words) {
    fmt::print("no fit image has more than {} usable words: no α beyond k = {}\n", t.max_words(), t.max_words());
  }
}

void run_tempering(const TemperingOptions& options) {
  const Dataset dataset = Dataset::load(paths::dataset_file(options.inputs.dataset));
  TemperingSettings settings;
  settings.max_words = options.max_words;
  settings.draws = options.draws;
  settings.seed = options.seed;
  // The fit reads train+val only; the test images' mean would leak the test set into α.
  const PriorSpec prior = fusion_prior(options.inputs, TestMeanPrior::refused);
  settings.prior_name = prior.name();
  settings.fusion.prior = prior_pmf(prior, dataset);
  settings.fusion.likelihood_floor = options.inputs.floor;
  const FusionCaches caches = load_fusion_caches(dataset, options.inputs.vision, options.inputs.language);
  const std::filesystem::path output =
      options.output.empty() ? paths::default_fusion_tempering() : std::filesystem::path(options.output);
  const Derived<FusionTempering> build = reuse_or_build_tempering(
      dataset, caches.vision, caches.vision_file, caches.language, caches.language_file, settings, output, options.force);
  print_tempering(build, output);
}

} // namespace

void add_perceive_tempering_command(CLI::App& perceive) {
  auto options = std::make_shared<TemperingOptions>();
  auto* command = perceive.add_subcommand(
      "tempering", "Fit the exponents α_k of tempered fusion, l_V · (Π l_L)^α_k · p(d), by K-fold on train+val");
  command->add_option("--max-words", options->max_words,
                      "K_max: fit α_1 … α_K, K = min(K_max, the most usable words of a train+val image)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--draws", options->draws, "R: draws of the words per image")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the word draws")->capture_default_str();
  add_fusion_input_options(*command, options->inputs, TestMeanPrior::refused, "uniform is the missions'");
  command->add_option("--out", options->output, "the tempering file (default: <results>/perception/fusion_tempering.h5)");
  command->add_flag("--force", options->force, "refit even when the file is up to date");
  command->callback([options] { run_tempering(*options); });
}

} // namespace hazsim::cli
