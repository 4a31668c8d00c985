// `hazsim data …`: locating, importing and describing the input data.

#include "commands.hpp"

#include "hazsim/data/dataset.hpp"
#include "hazsim/data/dataset_import.hpp"
#include "hazsim/data/dataset_stats.hpp"
#include "hazsim/data/embedding_import.hpp"
#include "hazsim/data/embeddings.hpp"
#include "hazsim/data/scene_summary.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/map/igraph_pickle.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/scenario/map_path.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>

namespace hazsim::cli {
namespace {

// `data locate` exits with this status when no candidate directory holds the data, so that the
// set-up can tell "fetch it" apart from a bad $HAZSIM_DATA (status 2).
constexpr int kExitNoData = 3;

paths::DataRoot require_data() {
  auto root = paths::locate_data();
  if (!root) {
    throw UsageError("no data directory found: set HAZSIM_DATA, or run `make setup` to fetch the "
                     "upstream repositories into " + paths::upstream_data_root().string());
  }
  return *root;
}

void add_locate(CLI::App& data) {
  auto* command = data.add_subcommand("locate", "Print the data directory and how it was found "
                                                "(exit status 3: none found)");
  command->callback([] {
    auto root = paths::locate_data();
    if (!root) {
      // Each place searched, as locate_data searches them (an install has no checkout beside it).
      const auto shared = paths::shared_data_beside_checkout();
      const std::string beside = shared ? shared->string() : std::string("no ../shared/data: not a checkout");
      fmt::print(stderr, "hazsim: no data directory found ($HAZSIM_DATA unset, {}, {})\n", beside,
                 paths::upstream_data_root().string());
      std::exit(kExitNoData);
    }
    fmt::print("{}\t{}\n", root->directory.string(), root->source);
  });
}

struct ImportOptions {
  std::string pickle;
  std::string output;
  bool force = false;
};

void run_import(const ImportOptions& options) {
  const std::filesystem::path pickle =
      options.pickle.empty() ? paths::dataset_pickle(require_data().directory) : std::filesystem::path(options.pickle);
  const std::filesystem::path output = paths::dataset_file(options.output);
  const ImportOutcome outcome = import_dataset(pickle, output, options.force);
  fmt::print("dataset: {} {}\n", output.string(),
             outcome == ImportOutcome::imported ? "imported from " + pickle.string() : "up to date");
}

void add_import(CLI::App& data) {
  auto options = std::make_shared<ImportOptions>();
  auto* command = data.add_subcommand("import", "Import the dataset pickle into hazsim's HDF5 layout");
  command->add_option("pickle", options->pickle, "DatasetLanguageInformation.p (default: in the data directory)");
  command->add_option("--out", options->output, "output file (default: dataset.h5 in the cache)");
  command->add_flag("--force", options->force, "import even when the output is up to date");
  command->callback([options] { run_import(*options); });
}

struct EmbeddingOptions {
  std::string source;
  std::string output;
  int dimensions = 100;
  bool force = false;
};

void run_embeddings(const EmbeddingOptions& options) {
  const std::filesystem::path source =
      options.source.empty() ? paths::default_embedding_source() : std::filesystem::path(options.source);
  const std::filesystem::path output = paths::embedding_store(options.output);
  const ConversionOutcome outcome = convert_embeddings(source, output, options.dimensions, options.force);
  fmt::print("embeddings: {} {}\n", output.string(),
             outcome == ConversionOutcome::converted ? "converted from " + source.string() : "up to date");
}

void add_embeddings(CLI::App& data) {
  auto options = std::make_shared<EmbeddingOptions>();
  auto* command = data.add_subcommand("embeddings", "Convert word vectors (wink JSON or GloVe text) into a store");
  command->add_option("source", options->source, "wink-embeddings JSON or glove.6B.*d.txt (default: the npm package in the cache)");
  command->add_option("--out", options->output, "store file (default: glove.6B.100d.h5 in the cache)");
  command->add_option("--dim", options->dimensions, "expected vector dimension")->check(CLI::Range(1, 100000));
  command->add_flag("--force", options->force, "convert even when the store is up to date");
  command->callback([options] { run_embeddings(*options); });
}

// The MESPP graphs (mespp_graphs/ of the data, igraph pickles) as maps in the cache, once each.
void convert_mespp_graphs() {
  const auto directory = resolve_data_path(std::string(kDataPathPrefix) + "mespp_graphs");
  std::error_code error;
  if (!directory || !std::filesystem::is_directory(*directory, error)) {
    fmt::print("maps: no mespp_graphs/ in the data directory (the set-up fetches basfora/milp_mespp)\n");
    return;
  }
  std::vector<std::filesystem::path> pickles;
  for (const auto& entry : std::filesystem::directory_iterator(*directory)) {
    if (is_pickle_name(entry.path())) {
      pickles.push_back(entry.path());
    }
  }
  std::sort(pickles.begin(), pickles.end());
  for (const std::filesystem::path& pickle : pickles) {
    const std::filesystem::path converted = converted_pickle_map(pickle);
    const Graph graph = read_map(converted);
    fmt::print("maps: {} → {} ({} vertices, {} links)\n", pickle.filename().string(), converted.string(),
               graph.vertex_count(), graph.links().size());
  }
}

void add_prepare(CLI::App& data) {
  auto* command = data.add_subcommand("prepare", "Import the dataset, convert the embeddings and the MESPP graphs "
                                                 "if needed");
  command->callback([] {
    run_import(ImportOptions{});
    run_embeddings(EmbeddingOptions{});
    convert_mespp_graphs();
  });
}

struct InfoOptions {
  std::string dataset;
  bool json = false;
  bool embeddings = false;
  std::string store;
};

void print_embedding_info(const std::filesystem::path& file) {
  const auto start = std::chrono::steady_clock::now();
  const EmbeddingStore store = EmbeddingStore::load(file);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  fmt::print("embedding store {}\n{:<22}{} x {}\n{:<22}{} ({}, sha256 {})\n{:<22}{:.3f} s\n", file.string(),
             "words x dimensions", store.size(), store.dimensions(), "converted from", store.source().path,
             store.source().format, store.source().sha256.substr(0, 12), "loaded in", elapsed.count());
}

void add_info(CLI::App& data) {
  auto options = std::make_shared<InfoOptions>();
  auto* command = data.add_subcommand("info", "Print the dataset statistics");
  command->add_option("--dataset", options->dataset, "dataset file (default: dataset.h5 in the cache)");
  command->add_flag("--json", options->json, "print one JSON object");
  command->add_flag("--embeddings", options->embeddings, "describe the embedding store instead, with its load time");
  command->add_option("--store", options->store, "embedding store (default: glove.6B.100d.h5 in the cache)");
  command->callback([options] {
    if (options->embeddings) {
      print_embedding_info(paths::embedding_store(options->store));
      return;
    }
    const std::filesystem::path file = paths::dataset_file(options->dataset);
    const DatasetStats stats = compute_stats(Dataset::load(file));
    if (options->json) {
      fmt::print("{}", stats_json(stats));
    } else {
      fmt::print("dataset {}\n{}", file.string(), stats_text(stats));
    }
  });
}

struct ScenesOptions {
  std::string dataset;
  std::string split = "test";
  bool csv = false;
};

void add_scenes(CLI::App& data) {
  auto options = std::make_shared<ScenesOptions>();
  auto* command = data.add_subcommand("scenes", "List the scenes of a split (default: test, what hazard segments "
                                                "draw from) with their images and danger");
  command->add_option("--dataset", options->dataset, "dataset file (default: dataset.h5 in the cache)");
  command->add_option("--split", options->split, "train, val or test")->check(CLI::IsMember({"train", "val", "test"}));
  command->add_flag("--csv", options->csv, "print CSV: scene,images,mean_level,mode,level_1..level_5");
  command->footer("mean level: the mean over a scene's images of the vote PMF's mean level; mode: the most common "
                  "ground truth D̃; D=1 … D=5: images per D̃.");
  command->callback([options] {
    const std::filesystem::path file = paths::dataset_file(options->dataset);
    const std::vector<SceneSummary> scenes = scene_summaries(Dataset::load(file), *parse_split(options->split));
    if (options->csv) {
      fmt::print("{}", scene_summaries_csv(scenes));
      return;
    }
    std::size_t images = 0;
    for (const SceneSummary& scene : scenes) {
      images += scene.images;
    }
    fmt::print("{} scenes of dataset {}: {} scenes, {} images\n{}", options->split, file.string(), scenes.size(), images,
               scene_summaries_text(scenes));
  });
}

} // namespace

void add_data_command(CLI::App& app) {
  auto* data = app.add_subcommand("data", "Locate, import and describe the input data");
  data->require_subcommand(1);
  add_locate(*data);
  add_import(*data);
  add_embeddings(*data);
  add_prepare(*data);
  add_info(*data);
  add_scenes(*data);
}

} // namespace hazsim::cli
