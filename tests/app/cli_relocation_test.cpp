// A copied checkout is self-contained: the same hazsim copied into two checkouts in different
// directories finds each its own results and caches (core/paths.hpp: nothing compiled in, the
// library found through $ORIGIN), and the same sweep gives byte-identical results.h5, summary.csv
// and summary.md in both (the caches and files recorded as `<results>/…`, `<hazsim>/…`).

#include "hazsim/core/subprocess.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/io/text_file.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using testing::SmallInputs;

// A checkout under `root`: the built CLI and library in build/, the two files that mark hazsim's
// home, the small scenario and its map in scenarios/, and the perception caches where a checkout
// keeps them (results/perception/).
fs::path make_checkout(const fs::path& root, const SmallInputs& inputs) {
  const fs::path source = fs::path(HAZSIM_TEST_SOURCE_DIR) / "..";
  const fs::path built = fs::path(HAZSIM_CLI).parent_path();
  fs::create_directories(root / "build");
  fs::create_directories(root / "scenarios");
  fs::create_directories(root / "tools");
  fs::create_directories(root / "results" / "perception");
  fs::copy_file(HAZSIM_CLI, root / "build" / "hazsim");
  fs::copy_file(built / "libhazsim.so.0", root / "build" / "libhazsim.so.0"); // the link's target
  fs::copy_file(source / "scenarios" / "iros22.toml", root / "scenarios" / "iros22.toml");
  fs::copy_file(source / "tools" / "import_dataset.py", root / "tools" / "import_dataset.py");
  fs::copy_file(inputs.dir / "diamond.json", root / "scenarios" / "diamond.json");
  testing::write_text(root / "scenarios" / "small.toml", inputs.scenario_text());
  fs::copy_file(inputs.files.language_cache, root / "results" / "perception" / "language_cache.h5");
  fs::copy_file(inputs.files.vision_cache, root / "results" / "perception" / "vision_cache.h5");
  return root;
}

ProcessResult sweep_in(const fs::path& checkout, const SmallInputs& inputs) {
  // No HAZSIM_RESULTS and no LD_LIBRARY_PATH: the checkout's own library and results directory.
  return run_process({"env", "-u", "HAZSIM_RESULTS", "-u", "LD_LIBRARY_PATH", (checkout / "build" / "hazsim").string(),
                      "sweep", (checkout / "scenarios" / "small.toml").string(), "--dataset", inputs.files.dataset,
                      "--quiet"});
}

TEST(CliRelocation, TwoCopiesOfACheckoutGiveTheSameBytes) {
  const SmallInputs inputs;
  testing::TempDir a, b;
  const fs::path first = make_checkout(a / "one" / "hazsim", inputs);
  const fs::path second = make_checkout(b / "elsewhere" / "deeper" / "hazsim", inputs);
  const ProcessResult one = sweep_in(first, inputs);
  ASSERT_EQ(one.exit_status, 0) << one.standard_error;
  const ProcessResult two = sweep_in(second, inputs);
  ASSERT_EQ(two.exit_status, 0) << two.standard_error;
  // Each wrote into its own checkout, with its own caches.
  for (const fs::path& checkout : {first, second}) {
    for (const char* file : {"results.h5", "summary.csv", "summary.md"}) {
      EXPECT_TRUE(fs::exists(checkout / "results" / "small" / file)) << checkout << " " << file;
    }
  }
  for (const char* file : {"results.h5", "summary.csv", "summary.md"}) {
    EXPECT_EQ(read_file(first / "results" / "small" / file), read_file(second / "results" / "small" / file)) << file;
  }
  const h5::Node results = h5::Node::open_file(first / "results" / "small" / "results.h5");
  EXPECT_EQ(results.string_attribute("vision_cache"), "<results>/perception/vision_cache.h5");
  EXPECT_EQ(results.string_attribute("scenario_file"), "<hazsim>/scenarios/small.toml");
  EXPECT_THAT(read_file(first / "results" / "small" / "summary.md"),
              ::testing::HasSubstr("vision cache: `<results>/perception/vision_cache.h5`"));
}

} // namespace
} // namespace hazsim
