// Where hazsim keeps its outputs (core/paths.hpp): `$HAZSIM_RESULTS`, else results/ in hazsim's
// home — the checkout its library was built in, found at run time — never the working directory,
// so that every command finds the same caches; and paths recorded the same in every checkout.
// Each test runs in its own process (gtest_discover_tests), so changing the environment is safe.

#include "hazsim/core/paths.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace hazsim {
namespace {

namespace fs = std::filesystem;

TEST(Paths, HomeIsTheCheckoutThisLibraryWasBuiltIn) {
  ASSERT_TRUE(paths::home());
  EXPECT_FALSE(paths::home()->installed);
  EXPECT_EQ(paths::home_directory(), fs::weakly_canonical(fs::path(HAZSIM_TEST_SOURCE_DIR) / ".."));
}

TEST(Paths, ResultsAreInTheCheckoutWhateverTheWorkingDirectory) {
  ::unsetenv("HAZSIM_RESULTS");
  const fs::path expected = paths::home_directory() / "results";
  EXPECT_EQ(paths::results_directory(), expected);
  EXPECT_TRUE(paths::results_directory().is_absolute());
  const fs::path before = fs::current_path();
  testing::TempDir elsewhere;
  fs::current_path(elsewhere.path());
  EXPECT_EQ(paths::results_directory(), expected);
  EXPECT_EQ(paths::default_language_cache(), expected / "perception" / "language_cache.h5");
  EXPECT_EQ(paths::default_vision_cache(), expected / "perception" / "vision_cache.h5");
  fs::current_path(before);
}

TEST(Paths, HazsimResultsOverridesTheDefault) {
  ::setenv("HAZSIM_RESULTS", "/tmp/hazsim-elsewhere", 1);
  EXPECT_EQ(paths::results_directory(), fs::path("/tmp/hazsim-elsewhere"));
  EXPECT_EQ(paths::perception_directory(), fs::path("/tmp/hazsim-elsewhere/perception"));
  ::setenv("HAZSIM_RESULTS", "", 1); // empty counts as unset
  EXPECT_EQ(paths::results_directory(), paths::home_directory() / "results");
}

TEST(Paths, RecordedPathsAreTheSameInEveryCheckout) {
  ::setenv("HAZSIM_RESULTS", "/tmp/hazsim-results-a", 1);
  ::setenv("HAZSIM_CACHE", "/tmp/hazsim-cache-a", 1);
  EXPECT_EQ(paths::portable("/tmp/hazsim-results-a/perception/vision_cache.h5"), "<results>/perception/vision_cache.h5");
  EXPECT_EQ(paths::portable("/tmp/hazsim-cache-a/dataset.h5"), "<cache>/dataset.h5");
  EXPECT_EQ(paths::portable(paths::home_directory() / "scenarios" / "iros22.toml"), "<hazsim>/scenarios/iros22.toml");
  EXPECT_EQ(paths::portable("scenarios/iros22.toml"), "scenarios/iros22.toml"); // relative: as typed
  EXPECT_EQ(paths::portable("/tmp/hazsim-results-ab/x.h5"), "/tmp/hazsim-results-ab/x.h5"); // a sibling is no child
  ::setenv("HAZSIM_RESULTS", "/tmp/hazsim-results-b", 1);
  EXPECT_EQ(paths::portable("/tmp/hazsim-results-b/perception/vision_cache.h5"), "<results>/perception/vision_cache.h5");
}

} // namespace
} // namespace hazsim
