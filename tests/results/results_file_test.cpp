// results.h5 (results/results_file.hpp): its bytes depend on its content only. A sweep written in
// blocks of 1, 7, 50 or the default number of runs, on one thread or two, gives one file, byte for
// byte, under the static hazard and an evolving one (the MPI tests add 3 ranks). With 16 cells a chunk holds 512 runs.

#include "hazsim/core/hash.hpp"

#include "sweep_resume_support.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using testing::SmallInputs;

// The resume tests' 14 cells and the hindsight planner's two metric columns: 16 cells.
constexpr const char* kWithMetrics = R"(
[[planners]]
name = "hindsight"
modalities = ["vision"]
)";

// `hazsim sweep` with --block-runs `block_runs` ("" for the default) and --threads `threads`.
ProcessResult sweep_in_blocks(const SmallInputs& inputs, const fs::path& scenario, const fs::path& out,
                              const std::string& block_runs, const std::string& threads) {
  std::vector<std::string> arguments = testing::sweep_arguments(inputs, scenario, out, {"--threads", threads});
  const auto flag = std::find(arguments.begin(), arguments.end(), "--block-runs"); // blocks of 50 unless told
  if (block_runs.empty()) {
    arguments.erase(flag, flag + 2);
  } else {
    *(flag + 1) = block_runs;
  }
  return testing::run_hazsim(arguments);
}

// Every block size and thread count gives the bytes of blocks of 50 on one thread.
void expect_one_file(const SmallInputs& inputs, std::uint64_t runs, const std::vector<std::string>& block_sizes,
                     const std::string& extra = "") {
  const fs::path scenario = inputs.write_scenario(testing::resume_scenario(inputs, runs, extra) + kWithMetrics,
                                                  fmt::format("runs-{}.toml", runs));
  const fs::path reference = inputs.dir / fmt::format("{}-reference", runs);
  ASSERT_EQ(sweep_in_blocks(inputs, scenario, reference, "50", "1").exit_status, 0);
  const std::string expected = sha256_file(reference / "results.h5");
  for (const std::string threads : {"1", "2"}) {
    for (const std::string& block_runs : block_sizes) {
      SCOPED_TRACE(fmt::format("{} runs, --block-runs {}, --threads {}", runs,
                               block_runs.empty() ? "(default)" : block_runs, threads));
      const fs::path out = inputs.dir / fmt::format("{}-blocks-{}-threads-{}", runs, block_runs, threads);
      const ProcessResult result = sweep_in_blocks(inputs, scenario, out, block_runs, threads);
      ASSERT_EQ(result.exit_status, 0) << result.standard_error;
      EXPECT_EQ(sha256_file(out / "results.h5"), expected);
    }
  }
}

// 600 runs: two chunks, the second begun inside a block of every size, down to blocks of one run.
TEST(ResultsFile, BytesAreTheSameForEveryBlockSizeAndThreadCount) {
  SmallInputs inputs;
  expect_one_file(inputs, 600, {"", "1", "7", "50"});
}

// Under an evolving hazard with closures, told to the forecast planner (each run's fire and closing
// times drawn when its world is).
TEST(ResultsFile, BytesAreTheSameForEveryBlockSizeAndThreadCountUnderAnEvolvingHazard) {
  SmallInputs inputs{SmallInputs::kEveryLevel};
  expect_one_file(inputs, 600, {"", "1", "7", "50"}, SmallInputs::kClosingHazard);
}

// 12,000 runs: 24 chunks, and the default blocks (600 runs) are larger than a chunk, so that one
// block fills several (written one chunk at a time, as smaller blocks' rows are). Before the rows
// were written chunk by chunk, the default's bytes differed from blocks of 7 and 50 here.
TEST(ResultsFile, BytesAreTheSameWhenABlockHoldsSeveralChunks) {
  SmallInputs inputs;
  expect_one_file(inputs, 12000, {"", "7", "50"});
}

} // namespace
} // namespace hazsim
