// `hazsim perceive vision`: the vision perception cache, from a real CNN's outputs
// (`--import preds.csv`) or from the calibrated surrogate CNN (the default, `--like VGG-13`).

#include "commands.hpp"

#include "hazsim/data/dataset.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/perception/likelihood_report.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/tables/vision_calibration.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/vision/vision_perception.hpp"
#include "hazsim/vision/vision_surrogate_fit.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <numeric>

namespace hazsim::cli {
namespace {

struct VisionOptions {
  std::string import_file;
  std::string like = "VGG-13";
  std::string calibrate_on = "test";
  bool table = false;
  std::uint64_t seed = 1;
  int folds = 9;
  std::string dataset;
  std::string output;
  bool force = false;
};

constexpr std::size_t kMissingListed = 10;

std::string metrics_line(std::string_view label, const DangerMetrics& m) {
  return fmt::format("  {:<46} {:7.1f} {:7.2f} {:9.1f}   ({} images)\n", label, 100 * m.top1, m.rmse,
                     100 * m.off_by_one, m.count);
}

std::vector<std::size_t> train_and_val(const Dataset& dataset) {
  std::vector<std::size_t> images = images_of_split(dataset, Split::train);
  const std::vector<std::size_t> val = images_of_split(dataset, Split::val);
  images.insert(images.end(), val.begin(), val.end());
  return images;
}

void print_surrogate_fit(const Dataset& dataset, const VisionCache& cache) {
  const nlohmann::json parameters = nlohmann::json::parse(cache.source_parameters);
  const auto& fit = parameters.at("fit");
  const auto& target = parameters.at("target");
  const auto& expected = fit.at("expected");
  const std::string on = fit.at("splits").get<std::string>();
  fmt::print("surrogate calibrated on the {} {} images (their votes and Table I's three numbers; no prediction of "
             "the paper's): sigma {:.4f}, lapse rate {:.4f}, temperature {:.4f}, smoothing {}; misfit {:.3g}, mean "
             "KL(p||c) {:.3f}\n",
             fit.at("images").get<std::size_t>(), on, parameters.at("noise_sd").get<double>(),
             parameters.at("lapse_rate").get<double>(), parameters.at("temperature").get<double>(),
             parameters.at("smoothing").get<double>(), fit.at("misfit").get<double>(), fit.at("mean_kl").get<double>());
  fmt::print("  {:<46} {:>7} {:>7} {:>9}\n", "", "top-1 %", "RMSE", "off-by-1 %");
  const std::string like = parameters.at("like").get<std::string>();
  fmt::print("  {:<46} {:7.1f} {:7.2f} {:9.1f}\n", fmt::format("target: paper's {} (Table I, test)", like),
             100 * target.at("top1").get<double>(), target.at("rmse").get<double>(),
             100 * target.at("off_by_1").get<double>());
  fmt::print("  {:<46} {:7.1f} {:7.2f} {:9.1f}\n", fmt::format("surrogate, expected over its noise, {}", on),
             100 * expected.at("top1").get<double>(), expected.at("rmse").get<double>(),
             100 * expected.at("off_by_1").get<double>());
  const std::string seed = std::to_string(parameters.at("seed").get<std::uint64_t>());
  fmt::print("{}", metrics_line("surrogate, seed " + seed + ", train+val", vision_metrics(dataset, cache, train_and_val(dataset))));
  const std::vector<std::size_t> test = images_of_split(dataset, Split::test);
  fmt::print("{}", metrics_line("surrogate, seed " + seed + ", test", vision_metrics(dataset, cache, test)));
  if (on != "test") {
    // Reported, never fitted: the surrogate's average on test when it was matched elsewhere.
    std::vector<DangerVotes> votes;
    std::vector<int> truth;
    for (std::size_t i : test) {
      votes.push_back(dataset.images()[i].votes);
      truth.push_back(dataset.images()[i].mode);
    }
    SurrogateParameters fitted;
    fitted.noise_sd = parameters.at("noise_sd").get<double>();
    fitted.lapse_rate = parameters.at("lapse_rate").get<double>();
    fitted.temperature = parameters.at("temperature").get<double>();
    fitted.smoothing = parameters.at("smoothing").get<double>();
    const DangerMetrics on_test = expected_surrogate_metrics(votes, truth, fitted);
    fmt::print("  {:<46} {:7.1f} {:7.2f} {:9.1f}   (reported, not fitted)\n",
               "surrogate, expected over its noise, test", 100 * on_test.top1, on_test.rmse, 100 * on_test.off_by_one);
  }
}

// vision_calibration.csv, beside the cache it describes (so that `--out` keeps the command out of
// <results>): the requested rows calibrated on test and on train+val, side by side.
void write_calibration_table(const Dataset& dataset, const std::vector<std::string>& rows, std::uint64_t seed,
                             const std::filesystem::path& cache) {
  std::vector<VisionCalibrationRow> table;
  for (const std::string& row : rows) {
    for (SurrogateCalibration on : {SurrogateCalibration::test, SurrogateCalibration::train_and_val}) {
      table.push_back(calibrate_surrogate(dataset, row, on, seed));
    }
  }
  const std::filesystem::path file = cache.parent_path() / "vision_calibration.csv";
  write_file_atomically(file, vision_calibration_csv(table));
  fmt::print("calibration of the surrogate (expected = over its noise on the 101 test images; test = seed {}'s "
             "draw there), target Table I:\n", seed);
  fmt::print("{}", table_text(vision_calibration_table(table), "  "));
  fmt::print("wrote {}\n", file.string());
}

void print_import_summary(const Dataset& dataset, const VisionCache& cache) {
  std::vector<std::size_t> all(dataset.images().size());
  std::iota(all.begin(), all.end(), std::size_t{0});
  const std::vector<std::size_t> missing = images_without_prediction(cache, all);
  std::array<std::size_t, kSplitCount> per_split{};
  for (std::size_t i : missing) {
    ++per_split[static_cast<std::size_t>(dataset.images()[i].split)];
  }
  if (missing.empty()) {
    fmt::print("every one of the {} images has a prediction\n", all.size());
  } else {
    fmt::print("images without a prediction: {} of {} (train {}, val {}, test {}); modalities that need them refuse "
               "to run\n",
               missing.size(), all.size(), per_split[0], per_split[1], per_split[2]);
    for (std::size_t k = 0; k < std::min(missing.size(), kMissingListed); ++k) {
      fmt::print("  {}\n", dataset.images()[missing[k]].img_path);
    }
    if (missing.size() > kMissingListed) {
      fmt::print("  … and {} more\n", missing.size() - kMissingListed);
    }
  }
  fmt::print("  {:<46} {:>7} {:>7} {:>9}\n", "imported CNN, images with a prediction", "top-1 %", "RMSE", "off-by-1 %");
  fmt::print("{}", metrics_line("train+val", vision_metrics(dataset, cache, train_and_val(dataset))));
  fmt::print("{}", metrics_line("test", vision_metrics(dataset, cache, images_of_split(dataset, Split::test))));
}

void run_vision(const VisionOptions& options) {
  const std::filesystem::path dataset_file = paths::dataset_file(options.dataset);
  const Dataset dataset = Dataset::load(dataset_file);
  VisionRequest request;
  request.source = options.import_file.empty() ? VisionSourceKind::surrogate : VisionSourceKind::import;
  request.like = options.like;
  if (request.source == VisionSourceKind::surrogate) {
    request.like_row = table_one_row(options.like); // an unknown row is refused before any work
  }
  request.seed = options.seed;
  request.calibrate_on = *parse_calibration(options.calibrate_on);
  request.import_file = options.import_file;
  request.folds = options.folds;
  const std::filesystem::path output =
      options.output.empty() ? paths::default_vision_cache() : std::filesystem::path(options.output);
  const Derived<VisionCache> build = reuse_or_build_vision_cache(dataset, request, output, options.force);
  const VisionCache& cache = build.content;

  fmt::print("vision cache: {} {}\n", output.string(), build.rebuilt ? "written" : "up to date");
  fmt::print("source: {}{}\n", cache.is_surrogate() ? "SURROGATE — " : "", cache.source_detail);
  if (cache.is_surrogate()) {
    print_surrogate_fit(dataset, cache);
    write_calibration_table(dataset, options.table ? table_one_row_names() : std::vector<std::string>{options.like},
                            options.seed, output);
  } else {
    print_import_summary(dataset, cache);
  }
  fmt::print("l_V ({}-fold over the scenes of train+val, truth = {}{}): rows y_V, columns D\n",
             cache.likelihood.per_fold.size(), cache.likelihood.truth, cache.is_surrogate() ? ", surrogate" : "");
  fmt::print("{}", likelihood_text(cache.likelihood.mean));
}

} // namespace

void add_perceive_vision_command(CLI::App& perceive) {
  auto options = std::make_shared<VisionOptions>();
  auto* command = perceive.add_subcommand(
      "vision", "Build the vision cache: y_V and confidences for every image, and l_V by K-fold over train+val");
  command->add_option("--import", options->import_file,
                      "CSV of a real CNN's outputs: rows img_path,c1,c2,c3,c4,c5 or img_path,class (any subset of "
                      "the images); without it the surrogate CNN is used");
  auto* like = command->add_option("--like", options->like,
                                   "surrogate: the Table I row to imitate (" + paper_table_one_names() + ")")
                   ->capture_default_str();
  auto* seed = command->add_option("--seed", options->seed, "surrogate: the noise seed")->capture_default_str();
  auto* calibrate = command->add_option("--calibrate-on", options->calibrate_on,
                                        "surrogate: match the row's expected metrics on the 'test' images (Table I is "
                                        "a test-set table) or on 'train+val'")
                        ->check(CLI::IsMember({"test", "train+val"}))
                        ->capture_default_str();
  auto* table = command->add_flag("--table", options->table,
                                  "surrogate: write vision_calibration.csv for every Table I row, calibrated on test "
                                  "and on train+val (otherwise only for --like)");
  command->add_option("--folds", options->folds, "K of the K-fold vision likelihood")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  command->add_option("--dataset", options->dataset, "dataset file (default: dataset.h5 in the cache)");
  command->add_option("--out", options->output, "cache file (default: <results>/perception/vision_cache.h5)");
  command->add_flag("--force", options->force, "rebuild even when the cache is up to date");
  like->excludes("--import");
  seed->excludes("--import");
  calibrate->excludes("--import");
  table->excludes("--import");
  command->callback([options] { run_vision(*options); });
}

} // namespace hazsim::cli
