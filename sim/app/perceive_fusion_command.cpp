// `hazsim perceive fusion --table`: Table III — vision, language and their Bayesian fusion on the
// test images, from the vision and language caches.

#include "commands.hpp"
#include "fusion_options.hpp"

#include "hazsim/data/dataset.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/tables/fusion_caches.hpp"
#include "hazsim/tables/fusion_table_build.hpp"
#include "hazsim/tables/fusion_table_report.hpp"
#include "hazsim/fusion/prior.hpp"
#include "hazsim/fusion/tempering.hpp"
#include "hazsim/tables/tempering_choice.hpp"
#include "hazsim/vision/vision_perception.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <memory>

namespace hazsim::cli {
namespace {
namespace fs = std::filesystem;

struct FusionOptions {
  bool table = false;
  int repeats = 200;
  std::uint64_t seed = 1;
  int max_words = 10;
  FusionInputOptions inputs;
  std::string tempering;
  std::string output;
  bool force = false;
};

void run_table(const FusionOptions& options) {
  const Dataset dataset = Dataset::load(paths::dataset_file(options.inputs.dataset));
  const FusionCaches caches = load_fusion_caches(dataset, options.inputs.vision, options.inputs.language);
  const VisionCache& vision = caches.vision;
  const LanguageCache& language = caches.language;

  FusionTableSettings settings;
  settings.repeats = options.repeats;
  settings.seed = options.seed;
  settings.max_words = options.max_words;
  settings.fusion.prior = prior_pmf(fusion_prior(options.inputs, TestMeanPrior::refused), dataset);
  settings.fusion.likelihood_floor = options.inputs.floor;
  const TemperingChoice tempering = choose_tempering(options.tempering, vision, language, options.inputs.floor);
  if (tempering.tempering) {
    settings.tempered_alpha = tempering.tempering->alphas();
  }
  CacheSources sources = sources_of(caches);
  describe_tempering_choice(sources, tempering);
  const fs::path directory = options.output.empty() ? paths::perception_directory() : fs::path(options.output);
  const Derived<StoredFusionTable> build =
      reuse_or_build_fusion_table(dataset, vision, language, settings, sources, directory, options.force);
  if (!build.rebuilt) {
    fmt::print("fusion table: {} up to date (inputs key {})\n", fusion_table_files(directory).file.string(),
               build.content.provenance.inputs_key.substr(0, 12));
  }
  fmt::print("{}\n{}: {}/fusion_table.{{csv,md,h5}}\n", fusion_table_text(build.content.table, build.content.sources),
             build.rebuilt ? "written" : "reused (csv and md rewritten from it)", directory.string());
}

} // namespace

void add_perceive_fusion_command(CLI::App& perceive) {
  auto options = std::make_shared<FusionOptions>();
  auto* command = perceive.add_subcommand(
      "fusion", "Bayesian fusion of vision and language: p(d | y_V, y_L1..y_Lm) ∝ l_V(y_V|d) Π l_L(y_Lk|d) p(d)");
  command->add_flag("--table", options->table,
                    "measure Table III on the test images (rows vision, language, VL-1 … VL-<max-words>); "
                    "reused from fusion_table.h5 while its inputs are unchanged");
  command->add_option("--repeats", options->repeats, "R: draws of the words, each over every test image")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the word draws")->capture_default_str();
  command->add_option("--max-words", options->max_words, "largest m of the VL-m rows")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  add_fusion_input_options(*command, options->inputs, TestMeanPrior::refused,
                           "uniform is the paper's, train+val the share of each D̃ among train+val images");
  command->add_option("--tempering", options->tempering,
                      "exponents of tempered fusion for rows VLt-1 … (default: <results>/perception/"
                      "fusion_tempering.h5 when it exists and fits the caches; without one, no VLt rows)");
  command->add_option("--out", options->output, "directory of the table files (default: <results>/perception)");
  command->add_flag("--force", options->force, "measure the table even when fusion_table.h5 is up to date");
  command->callback([options] {
    if (!options->table) {
      throw UsageError("perceive fusion: nothing to do; pass --table to measure Table III");
    }
    run_table(*options);
  });
}

} // namespace hazsim::cli
