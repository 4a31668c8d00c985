#pragma once
// Small synthetic inputs for the simulator's tests: a five-image dataset with keyword tuples, the
// matching language and vision caches with known likelihoods, a diamond-shaped map and a scenario
// over them, all written into a TempDir. Header-only (the test CMakeLists globs *_test.cpp).

#include "hazsim/perception/cache_sources.hpp"
#include "hazsim/data/dataset.hpp"
#include "hazsim/core/rng.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include "test_support.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <span>
#include <string>

namespace hazsim::testing {

// Images: 0, 1 calm (test scene "Calm/Room_1"); 2, 3 on fire (test scene "Fire/Hall_2");
// 4 in a training scene ("Train/Other_3").
inline Dataset small_dataset() {
  const auto image = [](std::string movie, std::string scene, std::string path, Split split, DangerVotes votes) {
    Image result;
    result.movie = std::move(movie);
    result.scene = std::move(scene);
    result.key = path;
    result.img_path = std::move(path);
    result.split = split;
    result.votes = votes;
    result.mode = ground_truth_level(votes);
    return result;
  };
  std::vector<Image> images{
      image("Calm", "Room_1", "test/calm/img0.png", Split::test, {15, 0, 0, 0, 0}),
      image("Calm", "Room_1", "test/calm/img1.png", Split::test, {10, 5, 0, 0, 0}),
      image("Fire", "Hall_2", "test/fire/img2.png", Split::test, {0, 0, 3, 4, 8}),
      image("Fire", "Hall_2", "test/fire/img3.png", Split::test, {0, 3, 3, 3, 6}),
      image("Train", "Other_3", "train/other/img4.png", Split::train, {1, 2, 9, 2, 1}),
  };
  std::vector<KeywordTuple> keywords{
      {0, "calm", 1},  {0, "quiet", 1},  {0, "empty room", 1}, {0, "safe", 2},
      {1, "calm", 1},  {1, "dust", 2},   {1, "chairs", 1},     {1, "dim light", 2},
      {2, "fire", 5},  {2, "smoke", 4},  {2, "heat", 5},       {2, "burning hall", 5},
      {3, "flames", 5}, {3, "smoke", 4}, {3, "danger", 4},     {3, "run", 5},
      {4, "boxes", 3}, {4, "mess", 3},
  };
  return Dataset::from_records(std::move(images), std::move(keywords), "synthetic", "small dataset");
}

// The small dataset and three more test images, of ground truth 2, 3 and 4, in a scene of their
// own ("Smoke/Stairs_6", used by no segment of the small scenario): an evolving hazard needs a test
// image of every level (docs/semantics.md §3.7), and the small dataset's test images are of levels
// 1 and 5 only.
inline Dataset every_level_dataset() {
  const Dataset small = small_dataset();
  std::vector<Image> images(small.images().begin(), small.images().end());
  std::vector<KeywordTuple> keywords(small.keywords().begin(), small.keywords().end());
  const std::array<DangerVotes, 3> votes{{{2, 10, 3, 0, 0}, {0, 3, 9, 3, 0}, {0, 0, 3, 9, 3}}};
  for (std::size_t k = 0; k < votes.size(); ++k) {
    Image image;
    image.movie = "Smoke";
    image.scene = "Stairs_6";
    image.img_path = image.key = fmt::format("test/smoke/img{}.png", 5 + k);
    image.split = Split::test;
    image.votes = votes[k];
    image.mode = ground_truth_level(votes[k]);
    images.push_back(image);
    const auto index = static_cast<std::uint32_t>(images.size() - 1);
    const int level = static_cast<int>(k) + 2;
    keywords.push_back({index, "haze", level});
    keywords.push_back({index, "smell", level});
    keywords.push_back({index, "cough", level + 1});
  }
  return Dataset::from_records(std::move(images), std::move(keywords), "synthetic", "small dataset, every level");
}

// l(i | d): `diagonal` on the diagonal, the rest of each column spread evenly.
inline StoredLikelihood diagonal_likelihood(double diagonal) {
  std::array<std::array<double, kDangerLevels>, kDangerLevels> rows{};
  for (int i = 0; i < kDangerLevels; ++i) {
    for (int d = 0; d < kDangerLevels; ++d) {
      rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(d)] = i == d ? diagonal : (1 - diagonal) / 4;
    }
  }
  return StoredLikelihood{LikelihoodMatrix::from_rows(rows), {}, {}, "mode"};
}

inline DangerPmf one_hot(int level) {
  DangerPmf pmf{};
  pmf[static_cast<std::size_t>(level - 1)] = 1;
  return pmf;
}

// Single words are classified as their rating; multi-word tuples are not usable.
inline LanguageCache small_language_cache(const Dataset& dataset) {
  LanguageCache cache;
  for (const KeywordTuple& tuple : dataset.keywords()) {
    const bool single = tuple.text.find(' ') == std::string::npos;
    cache.kind.push_back(single ? KeywordKind::single_word : KeywordKind::multi_word);
    cache.prediction.push_back(static_cast<std::int8_t>(tuple.rating));
    cache.probabilities.push_back(one_hot(tuple.rating));
    cache.cv_prediction.push_back(0); // no cross-validation behind this likelihood
    cache.cv_fold.push_back(-1);
  }
  cache.likelihood = diagonal_likelihood(0.6);
  cache.model = "synthetic";
  cache.model_parameters = "{}";
  cache.trained_on = "train";
  cache.provenance = Provenance{"synthetic", "", "test", "language-key"};
  return cache;
}

inline constexpr std::array<std::int8_t, 5> kSmallVisionPredictions{1, 2, 5, 4, 3};

// The predictions of every_level_dataset(): the small dataset's, then 2, 3, 4 for its smoke images.
inline constexpr std::array<std::int8_t, 8> kEveryLevelVisionPredictions{1, 2, 5, 4, 3, 2, 3, 4};

inline VisionCache small_vision_cache(bool surrogate = true, std::span<const std::int8_t> predictions =
                                                                 kSmallVisionPredictions) {
  VisionCache cache;
  for (std::int8_t prediction : predictions) {
    cache.prediction.push_back(prediction);
    cache.confidence.push_back(one_hot(prediction));
  }
  cache.likelihood = diagonal_likelihood(0.7);
  cache.source = surrogate ? "surrogate" : "import";
  cache.source_detail = "synthetic test cache";
  cache.provenance = Provenance{"synthetic", "", "test", "vision-key"};
  return cache;
}

// What a table records of its caches: a vision source of this kind, a language model, no tempering.
inline CacheSources table_sources(std::string kind, std::string label, std::string detail, std::string model,
                                  std::string trained_on) {
  CacheSources sources;
  sources.vision_source = std::move(kind);
  sources.vision_label = std::move(label);
  sources.vision_detail = std::move(detail);
  sources.language_model = std::move(model);
  sources.language_trained_on = std::move(trained_on);
  return sources;
}

// A diamond: s → a → e and s → b → e, plus a dead end s → d. Edges are undirected.
inline std::string diamond_map_json() {
  return R"({"directed": false, "multigraph": false, "graph": {},
 "nodes": [{"id": "s", "x": 0, "y": 0}, {"id": "a", "x": 1, "y": 1}, {"id": "b", "x": 1, "y": -1},
           {"id": "e", "x": 2, "y": 0, "exit": true}, {"id": "d", "x": -1, "y": 0}],
 "links": [{"source": "s", "target": "a"}, {"source": "a", "target": "e"},
           {"source": "s", "target": "b"}, {"source": "b", "target": "e"},
           {"source": "s", "target": "d", "length": 3}]}
)";
}

// All the files of a small experiment in one directory.
struct SmallInputs {
  //! SmallInputs inputs{SmallInputs::kEveryLevel}: the dataset is every_level_dataset().
  static constexpr struct EveryLevel {} kEveryLevel{};

  TempDir dir;
  Dataset dataset;
  ExperimentFiles files;

  SmallInputs() : SmallInputs(small_dataset(), kSmallVisionPredictions) {}
  explicit SmallInputs(EveryLevel) : SmallInputs(every_level_dataset(), kEveryLevelVisionPredictions) {}

  SmallInputs(Dataset data, std::span<const std::int8_t> vision_predictions) : dataset(std::move(data)) {
    dataset.save(dir / "dataset.h5");
    small_language_cache(dataset).save(dir / "language.h5");
    small_vision_cache(true, vision_predictions).save(dir / "vision.h5");
    write_text(dir / "diamond.json", diamond_map_json());
    files = ExperimentFiles{(dir / "dataset.h5").string(), (dir / "language.h5").string(),
                            (dir / "vision.h5").string(), ""};
  }

  //! A scenario on the diamond: a calm route via a, a burning route via b.
  std::string scenario_text(const std::string& planners = kPlanners, const std::string& extra = "") const {
    return fmt::format(R"(name = "small"
seed = 7
runs = 40
taus = [2, 4]
start = "s"
{}
[map]
file = "diamond.json"

[[segments]]
name = "calm"
vertices = ["s", "a", "d", "e"]
scenes = ["Calm/Room_1"]

[[segments]]
name = "fire"
vertices = ["b"]
scenes = ["Fire/Hall_2"]
{})",
                       extra, planners);
  }

  std::filesystem::path write_scenario(const std::string& text, const std::string& name = "small.toml") const {
    write_text(dir / name, text);
    return dir / name;
  }

  //! A fire that grows and spreads fast on the diamond's scale (arcs of √2 m at 1 m/s): a step
  //! every half second, the building's vertices at level 5 within a few seconds.
  static constexpr const char* kSpreadingHazard = R"(
[hazard]
model = "linear-spread"
kind = "fire"
step = 0.5
spread_mean = 0.3
spread_sd = 0.1
)";

  //! Fire spreading between compartments from one vertex of the "fire" segment drawn per run,
  //! a second per link on average, each burning vertex at level 5 two seconds after it ignites.
  static constexpr const char* kIgnitionHazard = R"(
[hazard]
model = "ignition-spread"
ignition_segment = "fire"
rate = 1.0
stages = [[0, 3], [1, 4], [2, 5]]
)";

  //! kSpreadingHazard told to the planners, with closures that depend on the run (a link at a level)
  //! and on time alone (a vertex), and the forecast planner that uses both: for the identity tests.
  static inline const std::string kClosingHazard = std::string(kSpreadingHazard) + R"(known = true

[[hazard.closures]]
link = ["a", "e"]
level = 4

[[hazard.closures]]
vertex = "b"
at = 1.5

[[planners]]
name = "forecast"
modalities = ["vision", "oracle"]
)";

  static constexpr const char* kPlanners = R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "L-2", "VL-2", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
)";
};

// A 12 × 12 grid (map/map_generators.hpp: exits in the middle of each outer wall) of the small
// dataset's scenes, fire on about a fifth of the vertices, missions from the centre, with the
// given [[planners]] tables. Writes grid.json into the inputs' directory.
inline std::string fire_grid_scenario(const SmallInputs& inputs, const std::string& planners) {
  const GridSpec spec{12, 12, 1.0};
  const Graph grid = grid_map(spec);
  std::string nodes;
  std::string links;
  std::string calm;
  std::string fire;
  RandomStream random(3, RandomPurpose::test);
  for (VertexIndex v = 0; v < grid.vertex_count(); ++v) {
    nodes += fmt::format("{}{{\"id\": \"v{}\", \"x\": {}, \"y\": {}, \"exit\": {}}}", v ? ", " : "", v,
                         grid.vertex(v).x, grid.vertex(v).y, grid.is_exit(v) ? "true" : "false");
    const bool burning = v != grid_centre(spec) && random.below(5) == 0;
    std::string& segment = burning ? fire : calm;
    segment += fmt::format("{}\"v{}\"", segment.empty() ? "" : ", ", v);
  }
  for (const Link& link : grid.links()) {
    links += fmt::format("{}{{\"source\": \"v{}\", \"target\": \"v{}\"}}", links.empty() ? "" : ", ", link.source,
                         link.target);
  }
  write_text(inputs.dir / "grid.json",
             fmt::format(R"({{"directed": false, "multigraph": false, "graph": {{}}, "nodes": [{}], "links": [{}]}})",
                         nodes, links));
  return fmt::format(R"(name = "fire-grid"
seed = 11
runs = 150
taus = [2, 3, 4]
start = "v{}"

[map]
file = "grid.json"

[[segments]]
name = "calm"
vertices = [{}]
scenes = ["Calm/Room_1"]

[[segments]]
name = "fire"
vertices = [{}]
scenes = ["Fire/Hall_2"]
{})",
                     grid_centre(spec), calm, fire, planners);
}

// An experiment of two [[planners]] tables with the same modalities: that every run of each cell of
// the first with `modality` ends as the same run of the matching cell of the second (the cells of
// the second follow those of the first, in the same order); an empty `modality` compares every cell.
// Returns how many cells were compared.
inline std::size_t expect_second_planner_as_first(const Experiment& experiment, const PlannerRegistry& registry,
                                                   std::string_view modality = {}) {
  const std::size_t half = experiment.cells().size() / 2;
  std::size_t compared = 0;
  for (std::size_t cell = 0; cell < half; ++cell) {
    if (!modality.empty() && experiment.cells()[cell].modality.name() != modality) {
      continue;
    }
    ++compared;
    for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
      EXPECT_EQ(replay_mission(experiment, registry, half + cell, run), replay_mission(experiment, registry, cell, run))
          << "cell " << cell << ", run " << run;
    }
  }
  return compared;
}

} // namespace hazsim::testing
