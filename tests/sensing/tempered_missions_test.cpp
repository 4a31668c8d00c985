// VLt-k in missions: the tempering exponents are read from their file, α = 1 reproduces VL-k run
// for run, a fitted α < 1 changes the beliefs as the tempered posterior says, and a file that does
// not belong to the caches or holds too few exponents is refused at the modality's line.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/engine/world.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/fusion/tempering.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;

// A tempering file for the small caches with these exponents α_1 … α_K.
void write_tempering(const std::filesystem::path& path, const std::vector<double>& alphas,
                     std::string vision_key = "vision-key") {
  FusionTempering tempering;
  for (std::size_t k = 0; k < alphas.size(); ++k) {
    TemperedWords row;
    row.words = static_cast<int>(k + 1);
    row.alpha = alphas[k];
    row.log_loss = 1;
    row.log_loss_at_one = 1;
    row.images = 2;
    row.samples = 2;
    tempering.rows.push_back(row);
  }
  tempering.folds = 3;
  tempering.fit_images = 2;
  tempering.sources.vision_inputs_key = std::move(vision_key);
  tempering.sources.language_inputs_key = "language-key";
  tempering.sources.vision_source = "surrogate";
  tempering.provenance = Provenance{"synthetic", "", "test", "tempering-key"};
  tempering.save(path);
}

class TemperedMissions : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  std::unique_ptr<LoadedExperiment> load(const std::string& modalities, const std::vector<double>& alphas,
                                         const std::string& vision_key = "vision-key") {
    write_tempering(inputs.dir / "tempering.h5", alphas, vision_key);
    ExperimentFiles files = inputs.files;
    files.tempering = (inputs.dir / "tempering.h5").string();
    const std::string planners = "\n[[planners]]\nname = \"risk-aware\"\nmodalities = [" + modalities + "]\n";
    return load_experiment(inputs.write_scenario(inputs.scenario_text(planners)), files, registry);
  }
};

TEST_F(TemperedMissions, AlphaOneReproducesVlkRunForRun) {
  const auto loaded = load("\"VL-2\", \"VLt-2\"", {1.0, 1.0, 1.0});
  const Experiment& experiment = *loaded->experiment;
  ASSERT_EQ(experiment.cell_name(0), "risk-aware/VL-2/τ=2");
  ASSERT_EQ(experiment.cell_name(2), "risk-aware/VLt-2/τ=2");
  World world;
  MissionWorkspace workspace;
  const auto planner = registry.create("risk-aware", PlannerParameters{});
  for (std::uint64_t run = 0; run < experiment.scenario().runs; ++run) {
    sample_world(experiment, run, world);
    for (std::size_t tau = 0; tau < 2; ++tau) {
      const MissionRecord plain = simulate_mission(experiment, tau, world, *planner, workspace);
      const MissionRecord tempered = simulate_mission(experiment, 2 + tau, world, *planner, workspace);
      EXPECT_EQ(plain, tempered) << "run " << run;
    }
  }
}

TEST_F(TemperedMissions, TheBeliefIsTheTemperedPosterior) {
  const auto loaded = load("\"VLt-2\"", {0.9, 0.5});
  const ObservationModel& model = loaded->experiment->observations();
  const LikelihoodMatrix vision = testing::small_vision_cache().likelihood.mean;
  const LikelihoodMatrix language = testing::small_language_cache(inputs.dataset).likelihood.mean;
  std::vector<std::uint32_t> scratch;
  RandomStream words(3, RandomPurpose::test);
  ObservationDetail detail;
  const DangerPmf belief = model.observe(*parse_modality("VLt-2"), 2, words, scratch, &detail);
  ASSERT_EQ(detail.words.size(), 2u);
  // p(d) ∝ l_V(y_V | d) · (l_L(y₁ | d) · l_L(y₂ | d))^α₂ · 1/5, α₂ = 0.5.
  DangerPmf expected{};
  double total = 0;
  for (int d = 1; d <= kDangerLevels; ++d) {
    const double words_likelihood = language(detail.words[0].second, d) * language(detail.words[1].second, d);
    expected[static_cast<std::size_t>(d - 1)] = vision(detail.vision, d) * std::pow(words_likelihood, 0.5);
    total += expected[static_cast<std::size_t>(d - 1)];
  }
  for (std::size_t d = 0; d < expected.size(); ++d) {
    EXPECT_NEAR(belief[d], expected[d] / total, 1e-12) << "level " << d + 1;
  }
}

TEST_F(TemperedMissions, AFileOfOtherCachesOrTooFewExponentsIsRefused) {
  try {
    load("\"VLt-2\"", {0.9, 0.5}, "another-vision-key");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("(planners[0].modalities[0]): VLt-2 needs exponents fitted on the caches in "
                                        "use, but"));
    EXPECT_THAT(error.what(), HasSubstr("fitted on another vision cache"));
  }
  try {
    load("\"VLt-2\"", {0.9});
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("VLt-2: "));
    EXPECT_THAT(error.what(), HasSubstr("holds exponents for 1..1 words only"));
  }
}

TEST_F(TemperedMissions, WithoutATemperingFileTheMessageSaysHowToMakeOne) {
  ExperimentFiles files = inputs.files;
  files.tempering = (inputs.dir / "missing.h5").string();
  const std::string planners = "\n[[planners]]\nname = \"risk-aware\"\nmodalities = [\"VLt-1\"]\n";
  try {
    load_experiment(inputs.write_scenario(inputs.scenario_text(planners)), files, registry);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("missing.h5: no such file: the scenario's modalities need the exponents of "
                                        "tempered fusion (make it with `hazsim perceive tempering`"));
  }
}

} // namespace
} // namespace hazsim
