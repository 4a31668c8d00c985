// Scenario TOML files (`hazsim sweep|run SCENARIO`): toml++'s parser, hazsim's scenario checks,
// their resolution against the data (Experiment: scene names, test split, vision estimates,
// words a human can say) and, for an accepted scenario, a short sweep and one replayed trace (or,
// under an evolving [hazard], its first steps as `hazsim hazard` computes them).
//
// The real caches are not needed: a synthetic dataset and caches are built in memory. Beside the
// scenario file lie two maps a scenario can name, `map.json` (node-link) and `school-VGraph.txt`
// with its `school-EGraph.txt` (the authors' format), so that seeds and mutants resolve paths.
// Scenes of the synthetic dataset: "Calm/Room_1" and "Fire/Hall_2" (test, with words and vision
// estimates), "Blind/Dark_4" (test, no vision estimate), "Mute/Quiet_5" (test, no usable word) and
// "Train/Other_3" (train).
#include "fuzz_support.hpp"

#include "hazsim/scenario/experiment.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/engine/hazard_run.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/scenario/scenario.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/engine/sweep.hpp"

#include <algorithm>
#include <array>
#include <filesystem>

namespace {

namespace fs = std::filesystem;
using namespace hazsim;

Image image(std::string movie, std::string scene, std::string path, Split split, DangerVotes votes) {
  Image result;
  result.movie = std::move(movie);
  result.scene = std::move(scene);
  result.key = path;
  result.img_path = std::move(path);
  result.split = split;
  result.votes = votes;
  result.mode = ground_truth_level(votes);
  return result;
}

Dataset synthetic_dataset() {
  return Dataset::from_records(
      {image("Calm", "Room_1", "test/calm/0.png", Split::test, {15, 0, 0, 0, 0}),
       image("Calm", "Room_1", "test/calm/1.png", Split::test, {10, 5, 0, 0, 0}),
       image("Fire", "Hall_2", "test/fire/2.png", Split::test, {0, 0, 3, 4, 8}),
       image("Train", "Other_3", "train/other/3.png", Split::train, {1, 2, 9, 2, 1}),
       image("Blind", "Dark_4", "test/blind/4.png", Split::test, {0, 5, 10, 0, 0}),
       image("Mute", "Quiet_5", "test/mute/5.png", Split::test, {0, 0, 0, 5, 10}),
       // Levels 2 and 4, so that the test split holds every level and an evolving hazard is not
       // refused (a vertex whose level changes must find an image of its new level).
       image("Smoke", "Stairs_6", "test/smoke/6.png", Split::test, {0, 10, 3, 2, 0}),
       image("Smoke", "Stairs_6", "test/smoke/7.png", Split::test, {0, 1, 2, 10, 2})},
      {{0, "calm", 1}, {0, "quiet", 1}, {1, "dust", 2}, {1, "calm", 1}, {2, "fire", 5}, {2, "smoke", 4},
       {3, "boxes", 3}, {4, "dark", 2}, {4, "night", 3}, {5, "loud noise", 4}, {6, "haze", 2}, {7, "smoke", 4}},
      "fuzz", "fuzz dataset");
}

StoredLikelihood diagonal_likelihood(double diagonal) {
  std::array<std::array<double, kDangerLevels>, kDangerLevels> rows{};
  for (std::size_t i = 0; i < kDangerLevels; ++i) {
    for (std::size_t d = 0; d < kDangerLevels; ++d) {
      rows[i][d] = i == d ? diagonal : (1 - diagonal) / 4;
    }
  }
  return StoredLikelihood{LikelihoodMatrix::from_rows(rows), {}, {}, "mode"};
}

DangerPmf one_hot(int level) {
  DangerPmf pmf{};
  pmf[static_cast<std::size_t>(level - 1)] = 1;
  return pmf;
}

LanguageCache synthetic_language(const Dataset& dataset) {
  LanguageCache cache;
  for (const KeywordTuple& tuple : dataset.keywords()) {
    const bool single = tuple.text.find(' ') == std::string::npos;
    cache.kind.push_back(single ? KeywordKind::single_word : KeywordKind::multi_word);
    cache.prediction.push_back(static_cast<std::int8_t>(tuple.rating));
    cache.probabilities.push_back(one_hot(tuple.rating));
  }
  cache.likelihood = diagonal_likelihood(0.6);
  cache.model = "fuzz";
  cache.trained_on = "train";
  return cache;
}

VisionCache synthetic_vision() {
  VisionCache cache;
  for (const std::int8_t prediction : std::array<std::int8_t, 8>{1, 2, 5, 3, 0, 4, 2, 4}) {
    cache.prediction.push_back(prediction);
    cache.confidence.push_back(prediction == 0 ? DangerPmf{} : one_hot(prediction));
  }
  cache.likelihood = diagonal_likelihood(0.7);
  cache.source = "surrogate";
  return cache;
}

struct Data {
  fs::path directory;
  Dataset dataset = synthetic_dataset();
  LanguageCache language = synthetic_language(dataset);
  VisionCache vision = synthetic_vision();
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  Data() : directory(fuzz::scratch_file("-scenario")) {
    fs::create_directories(directory);
    fuzz::write_bytes(directory / "map.json", R"({"directed": false, "nodes": [
 {"id": "s", "x": 0, "y": 0}, {"id": "a", "x": 1, "y": 1}, {"id": "b", "x": 1, "y": -1},
 {"id": "e", "x": 2, "y": 0, "exit": true}, {"id": 7, "x": -1, "y": 0, "room": "Gym", "floor": 1}],
 "links": [{"source": "s", "target": "a"}, {"source": "a", "target": "e"}, {"source": "s", "target": "b"},
 {"source": "b", "target": "e"}, {"source": "s", "target": 7, "length": 3}]})");
    fuzz::write_bytes(directory / "school-VGraph.txt", "fuzz school\nID X Y\n1 0 0\n2 1 0\n3 2 0\n4 1 1\n");
    fuzz::write_bytes(directory / "school-EGraph.txt", "fuzz school\nID v1 v2\n1 1 2\n2 2 3\n3 2 4\n");
  }
};

// Bounds that keep one input fast; the checks being fuzzed do not depend on them.
constexpr std::uint64_t kMaxRuns = 3;
constexpr std::uint64_t kMaxSteps = 40;
constexpr std::size_t kMaxCells = 64;

void simulate(const Experiment& experiment, const PlannerRegistry& registry) {
  if (experiment.cells().size() > kMaxCells) {
    return;
  }
  (void)run_sweep(experiment, registry);
  std::vector<TraceEntry> trace;
  (void)replay_mission(experiment, registry, experiment.cells().size() - 1, 0, &trace);
  (void)format_trace(experiment, trace);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Data inputs;
  fuzz::expect_clean([&] {
    Scenario scenario = parse_scenario(std::string(fuzz::as_text(data, size)), inputs.directory / "fuzz.toml",
                                       inputs.registry, read_referenced_map);
    (void)resolved_scenario_json(scenario);
    if (scenario_needs_tempering(scenario)) {
      return; // the fuzzed inputs hold no tempering file; its checks are tested in tests/
    }
    scenario.runs = std::min(scenario.runs, kMaxRuns);
    scenario.step_cap = std::min(scenario.step_cap, kMaxSteps);
    PerceptionInputs perception;
    perception.dataset = &inputs.dataset;
    perception.language = &inputs.language;
    perception.vision = &inputs.vision;
    perception.dataset_file = "dataset.h5";
    perception.language_file = "language.h5";
    perception.vision_file = "vision.h5";
    if (!scenario.hazard.is_static()) {
      // As `hazsim hazard` does: the evolving hazard over the scenario loaded with the static model.
      Scenario as_static = scenario;
      as_static.hazard = HazardSpec{};
      const Experiment experiment(std::move(as_static), perception);
      const HazardRun run = simulate_hazard_run(experiment, scenario.hazard, 0, 1e9, kMaxSteps);
      (void)hazard_run_json(experiment, scenario.hazard, run);
      (void)hazard_run_text(experiment, scenario.hazard, run);
    }
    // Then the missions themselves, under whatever hazard and closures the scenario says.
    const Experiment experiment(std::move(scenario), perception);
    simulate(experiment, inputs.registry);
  });
  return 0;
}
