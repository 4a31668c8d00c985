// The fit of the spatial coupling: it recovers λ from counts the model made, gives 0 for
// independent levels, and on the training families gives the planners' default.

#include "hazsim/study/spatial_coupling_fit.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/planners/spatial_beliefs.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace hazsim {
namespace {

using PairCounts = std::array<DangerPmf, kDangerLevels>;

TEST(SpatialCouplingFit, RecoversTheCouplingOfCountsTheModelMade) {
  const DangerPmf prior{0.4, 0.25, 0.15, 0.12, 0.08};
  for (double lambda : {0.05, 0.3, 0.8}) {
    PairCounts counts{};
    for (int a = 0; a < kDangerLevels; ++a) {
      for (int b = 0; b < kDangerLevels; ++b) {
        // P(a, b) = P(b) (λ [a = b] + (1 − λ) P(a)), scaled to 1000 pairs.
        counts[a][b] = 1000 * prior[b] * (lambda * (a == b) + (1 - lambda) * prior[a]);
      }
    }
    EXPECT_NEAR(fit_coupling_to_counts(counts, prior), lambda, 1e-9);
  }
}

TEST(SpatialCouplingFit, IndependentLevelsGiveNoCoupling) {
  const DangerPmf prior{0.2, 0.2, 0.2, 0.2, 0.2};
  PairCounts counts{};
  for (int a = 0; a < kDangerLevels; ++a) {
    for (int b = 0; b < kDangerLevels; ++b) {
      counts[a][b] = 40.0 * (a == b ? 0.5 : 1.0); // fewer agreements than chance: no positive λ fits better
    }
  }
  EXPECT_EQ(fit_coupling_to_counts(counts, prior), 0.0);
}

TEST(SpatialCouplingFit, TheTrainingFamiliesGiveThePlannersDefault) {
  if (!paths::locate_data()) {
    GTEST_SKIP() << "no data directory: run make setup";
  }
  const std::filesystem::path training = std::filesystem::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "scenarios" /
                                         "families" / "training";
  const std::vector<FamilySpec> families{load_family(training / "school-blobs-training.toml"),
                                         load_family(training / "school-segments-training.toml")};
  const SpatialCouplingFit fit =
      fit_spatial_coupling(families, testing::real_dataset(), PlannerRegistry::with_builtins());
  EXPECT_EQ(fit.scenarios, 200u);
  EXPECT_NEAR(fit.coupling, kFittedCoupling, 5e-5) << "re-fit: hazsim fit spatial scenarios/families/training/*.toml";
  EXPECT_GT(fit.log_likelihood, fit.independent_log_likelihood);
}

} // namespace
} // namespace hazsim
