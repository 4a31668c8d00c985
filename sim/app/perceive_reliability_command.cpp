// `hazsim perceive reliability`: how well the estimated survival ŝ of each modality matches the
// survival a mission meets on the test images (Brier score, calibration error, reliability diagram
// data), written to reliability.csv and reliability.h5.

#include "commands.hpp"
#include "fusion_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/tables/fusion_caches.hpp"
#include "hazsim/fusion/prior.hpp"
#include "hazsim/tables/reliability.hpp"
#include "hazsim/tables/reliability_report.hpp"
#include "hazsim/fusion/tempering.hpp"
#include "hazsim/tables/tempering_choice.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/vision/vision_perception.hpp"

#include <fmt/format.h>

#include <charconv>
#include <memory>

namespace hazsim::cli {
namespace {

struct ReliabilityOptions {
  std::string words = "1,2,3,5,10";
  int draws = ReliabilitySettings{}.draws;
  std::uint64_t seed = 1;
  FusionInputOptions inputs;
  std::string tempering;
  std::string output;
};

// "1,2,3,5,10": positive word counts.
std::vector<int> parse_words(const std::string& text) {
  std::vector<int> words;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    int value = 0;
    const auto [end, error] = std::from_chars(text.data() + start, text.data() + comma, value);
    if (error != std::errc{} || end != text.data() + comma || value < 1 || value > 1000) {
      throw UsageError(fmt::format("--words '{}': expected word counts 1 … 1000 separated by commas, e.g. 1,2,3,5,10",
                                   text));
    }
    words.push_back(value);
    start = comma + 1;
  }
  return words;
}

void run_reliability(const ReliabilityOptions& options) {
  ReliabilitySettings settings;
  settings.words = parse_words(options.words);
  settings.draws = options.draws;
  settings.seed = options.seed;
  const Dataset dataset = Dataset::load(paths::dataset_file(options.inputs.dataset));
  const PriorSpec prior = fusion_prior(options.inputs, TestMeanPrior::allowed);
  settings.fusion.prior = prior_pmf(prior, dataset);
  settings.prior_name = prior.name();
  settings.fusion.likelihood_floor = options.inputs.floor;
  const FusionCaches caches = load_fusion_caches(dataset, options.inputs.vision, options.inputs.language);
  const TemperingChoice tempering =
      choose_tempering(options.tempering, caches.vision, caches.language, options.inputs.floor);
  if (tempering.tempering) {
    settings.tempered_alpha = tempering.tempering->alphas();
  }
  const ReliabilityTable table =
      compute_reliability(reliability_inputs(dataset, caches.vision, caches.language), settings);
  CacheSources sources = sources_of(caches);
  describe_tempering_choice(sources, tempering);
  const std::filesystem::path directory =
      options.output.empty() ? paths::perception_directory() : std::filesystem::path(options.output);
  write_file_atomically(directory / "reliability.csv", reliability_csv(table, sources));
  save_reliability(directory / "reliability.h5", table, sources,
                   reliability_provenance(dataset.source_sha256(), caches.language.provenance.embeddings_sha256,
                                          caches.vision.provenance.inputs_key, caches.language.provenance.inputs_key,
                                          settings));
  fmt::print("{}\nwritten: {}/reliability.{{csv,h5}} (diagram: /usr/bin/python3 analysis/plot_reliability.py)\n",
             reliability_text(table, sources), directory.string());
}

} // namespace

void add_perceive_reliability_command(CLI::App& perceive) {
  auto options = std::make_shared<ReliabilityOptions>();
  auto* command = perceive.add_subcommand(
      "reliability", "How well each modality's estimated survival ŝ = Σ_(d≤τ) b(d) matches the survival met on the "
                     "test images: Brier score, calibration error, reliability diagram");
  command->add_option("--words", options->words, "k of the VL-k and VLt-k rows, comma-separated (L-1 is always measured)")
      ->capture_default_str();
  command->add_option("--draws", options->draws, "R: draws of words and outcomes per test image")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  command->add_option("--seed", options->seed, "seed of the draws")->capture_default_str();
  add_fusion_input_options(*command, options->inputs, TestMeanPrior::allowed,
                           "uniform is the missions', test-mean the test images' mean vote PMF");
  command->add_option("--tempering", options->tempering,
                      "exponents for the VLt-k rows (default: <results>/perception/fusion_tempering.h5 when it exists "
                      "and fits the caches; without one, no VLt rows)");
  command->add_option("--out", options->output, "directory of reliability.{csv,h5} (default: <results>/perception)");
  command->callback([options] { run_reliability(*options); });
}

} // namespace hazsim::cli
