// Where hazsim keeps its outputs (core/paths.hpp): `$HAZSIM_RESULTS`, else results/ in the source
// tree — never the working directory, so that every command finds the same caches. Each test runs
// in its own process (gtest_discover_tests), so changing the environment here is safe.

#include "hazsim/core/paths.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

namespace hazsim {
namespace {

namespace fs = std::filesystem;

TEST(Paths, ResultsAreInTheSourceTreeWhateverTheWorkingDirectory) {
  ::unsetenv("HAZSIM_RESULTS");
  const fs::path expected = paths::source_directory() / "results";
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
  EXPECT_EQ(paths::results_directory(), paths::source_directory() / "results");
}

} // namespace
} // namespace hazsim
