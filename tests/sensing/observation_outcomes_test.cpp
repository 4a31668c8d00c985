// ObservationModel::outcomes, the exact distribution of an observation's belief, against the
// observations themselves: over 20,000 draws of the words per image, every belief observe() gives
// is one of the outcomes (to 1e-9), and each outcome turns up as often as its probability says
// (within 4.5 standard errors); the probabilities sum to 1.

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/sensing/observation_model.hpp"

#include "sim_fixtures.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hazsim {
namespace {

TEST(ObservationOutcomes, AreTheDistributionOfWhatObservingGives) {
  testing::SmallInputs inputs;
  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(inputs.write_scenario(inputs.scenario_text(R"(
[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "L-1", "VL-2", "L-3"]
)")),
                                      inputs.files, registry);
  const ObservationModel& model = loaded->experiment->observations();
  std::vector<std::uint32_t> scratch;
  std::size_t checked = 0;
  for (const char* name : {"no-sensor", "vision", "L-1", "VL-2", "L-3"}) {
    const Modality modality = *parse_modality(name);
    for (std::uint32_t image = 0; image < model.image_count(); ++image) {
      const std::vector<BeliefOutcome> outcomes = model.outcomes(modality, image);
      double total = 0;
      for (const BeliefOutcome& outcome : outcomes) {
        total += outcome.probability;
      }
      EXPECT_NEAR(total, 1.0, 1e-12) << name << ", image " << image;
      constexpr int kDraws = 20'000;
      std::vector<int> seen(outcomes.size(), 0);
      for (int draw = 0; draw < kDraws; ++draw) {
        RandomStream words(11, RandomPurpose::test, image, static_cast<std::uint64_t>(draw));
        const DangerPmf belief = modality.kind == ModalityKind::no_sensor
                                     ? model.initial_belief(modality, image)
                                     : model.observe(modality, image, words, scratch);
        std::size_t match = outcomes.size();
        for (std::size_t o = 0; o < outcomes.size() && match == outcomes.size(); ++o) {
          bool same = true;
          for (std::size_t d = 0; d < belief.size(); ++d) {
            same = same && std::abs(belief[d] - outcomes[o].belief[d]) <= 1e-9;
          }
          match = same ? o : match;
        }
        ASSERT_LT(match, outcomes.size()) << name << ", image " << image << ": a belief no outcome gives";
        ++seen[match];
      }
      for (std::size_t o = 0; o < outcomes.size(); ++o) {
        const double p = outcomes[o].probability;
        EXPECT_NEAR(seen[o] / double{kDraws}, p, 4.5 * std::sqrt(p * (1 - p) / kDraws) + 1e-12)
            << name << ", image " << image << ", outcome " << o;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 5 * model.image_count());
  // The belief model's outcomes are a distribution at every level, and include every belief a
  // mission forms (checked on missions in optimal_planner_test.cpp).
  for (const char* name : {"vision", "L-1", "VL-2", "L-3"}) {
    for (int level = 1; level <= kDangerLevels; ++level) {
      double total = 0;
      for (const BeliefOutcome& outcome : model.belief_model_outcomes(*parse_modality(name), level)) {
        total += outcome.probability;
      }
      EXPECT_NEAR(total, 1.0, 1e-9) << name << ", level " << level;
    }
  }
}

} // namespace
} // namespace hazsim
