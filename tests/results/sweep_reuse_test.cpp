// `hazsim sweep … --reuse` (ResumableSweepOptions::reuse): a finished sweep in the output directory
// made from the same inputs is returned without simulating — the same printed table, the summaries
// untouched or rewritten byte for byte — and any change of the scenario, of a perception cache, of
// --runs or --records, or an interrupted sweep in the way, runs the sweep instead.

#include "hazsim/io/text_file.hpp"
#include "hazsim/results/sweep_journal.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <regex>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::SmallInputs;

struct SweepReuse : ::testing::Test {
  SmallInputs inputs;
  fs::path scenario = inputs.write_scenario(inputs.scenario_text());
  fs::path out = inputs.dir / "out";

  ProcessResult sweep(const std::vector<std::string>& extra = {}, const std::vector<std::string>& environment = {},
                      const fs::path& scenario_file = {}) const {
    std::vector<std::string> arguments{"sweep",
                                       (scenario_file.empty() ? scenario : scenario_file).string(),
                                       "--out",
                                       out.string(),
                                       "--dataset",
                                       inputs.files.dataset,
                                       "--language-cache",
                                       inputs.files.language_cache,
                                       "--vision-cache",
                                       inputs.files.vision_cache};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    return testing::run_hazsim(arguments, environment);
  }

  // The first sweep, and what it left.
  ProcessResult original;
  std::string results, csv, markdown;

  void SetUp() override {
    original = sweep({"--reuse"});
    ASSERT_EQ(original.exit_status, 0) << original.standard_error;
    EXPECT_THAT(original.standard_error, HasSubstr("not reusing " + out.string() + ": it holds no results.h5"));
    results = read_file(out / "results.h5");
    csv = read_file(out / "summary.csv");
    markdown = read_file(out / "summary.md");
  }

  void expect_reused(const ProcessResult& result) const {
    ASSERT_EQ(result.exit_status, 0) << result.standard_error;
    EXPECT_THAT(result.standard_output, StartsWith("reused: " + (out / "results.h5").string() +
                                                   " is a finished sweep of the same inputs (inputs key "));
    EXPECT_THAT(result.standard_output, Not(HasSubstr("\nsimulated ")));
    EXPECT_EQ(read_file(out / "results.h5"), results);
  }

  void expect_simulated(const ProcessResult& result, const std::string& reason) const {
    ASSERT_EQ(result.exit_status, 0) << result.standard_error;
    EXPECT_THAT(result.standard_error, HasSubstr("not reusing " + out.string() + ": " + reason));
    EXPECT_THAT(result.standard_output, Not(HasSubstr("reused")));
    EXPECT_THAT(result.standard_output, HasSubstr("\nsimulated "));
  }
};

// The report without its first line (reused) or its last (the simulation's timing).
std::string without_first_line(const std::string& text) { return text.substr(text.find('\n') + 1); }
std::string without_last_line(const std::string& text) {
  return text.substr(0, text.rfind('\n', text.size() - 2) + 1);
}

TEST_F(SweepReuse, IdenticalInputsAreReusedWithTheSameTableAndFiles) {
  const ProcessResult again = sweep({"--reuse"});
  expect_reused(again);
  EXPECT_EQ(without_first_line(again.standard_output), without_last_line(original.standard_output));
  EXPECT_EQ(again.standard_error, "") << "nothing simulated, so no progress either";
  EXPECT_EQ(read_file(out / "summary.csv"), csv);
  EXPECT_EQ(read_file(out / "summary.md"), markdown);
  EXPECT_FALSE(fs::exists(SweepJournal::directory_of(out)));
  // Without --reuse the sweep runs again, as before.
  const ProcessResult rerun = sweep();
  ASSERT_EQ(rerun.exit_status, 0) << rerun.standard_error;
  EXPECT_THAT(rerun.standard_output, HasSubstr("\nsimulated "));
  EXPECT_EQ(read_file(out / "results.h5"), results) << "the same sweep gives the same bytes";
}

TEST_F(SweepReuse, MissingSummariesAreWrittenAgainByteForByte) {
  fs::remove(out / "summary.csv");
  fs::remove(out / "summary.md");
  expect_reused(sweep({"--reuse", "--quiet"}));
  EXPECT_EQ(read_file(out / "summary.csv"), csv);
  EXPECT_EQ(read_file(out / "summary.md"), markdown);
}

TEST_F(SweepReuse, AChangedScenarioIsNotReused) {
  const fs::path changed = inputs.write_scenario(
      std::regex_replace(inputs.scenario_text(), std::regex("seed = 7"), "seed = 8"), "small.toml");
  ASSERT_EQ(changed, scenario); // the same file, edited
  expect_simulated(sweep({"--reuse"}), "its results.h5 was made from other inputs");
  EXPECT_NE(read_file(out / "results.h5"), results);
  // The new results are then reused in turn.
  results = read_file(out / "results.h5");
  expect_reused(sweep({"--reuse"}));
}

TEST_F(SweepReuse, AChangedCacheIsNotReused) {
  VisionCache vision = testing::small_vision_cache();
  vision.provenance.inputs_key = "another vision cache";
  vision.save(inputs.files.vision_cache);
  expect_simulated(sweep({"--reuse"}), "its results.h5 was made from other inputs");
  LanguageCache language = testing::small_language_cache(inputs.dataset);
  language.provenance.inputs_key = "another language cache";
  language.save(inputs.files.language_cache);
  expect_simulated(sweep({"--reuse"}), "its results.h5 was made from other inputs");
}

TEST_F(SweepReuse, OtherRunsOrRecordsAreNotReused) {
  expect_simulated(sweep({"--reuse", "--runs", "20"}), "its results.h5 has 40 runs per cell, not 20");
  expect_simulated(sweep({"--reuse", "--runs", "20", "--records", "none"}),
                   "its results.h5 has records 'all', not 'none'");
  expect_simulated(sweep({"--reuse"}), "its results.h5 has 20 runs per cell, not 40");
  EXPECT_EQ(read_file(out / "results.h5"), results) << "back to the first sweep's inputs: the same bytes";
  expect_reused(sweep({"--reuse"}));
}

TEST_F(SweepReuse, AnInterruptedSweepIsNeverReusedNorOverwritten) {
  // Killed after results.h5 and the summaries were in place but before the journal was removed.
  const int killed = sweep({"--restart"}, {"HAZSIM_TEST_KILL_AT=results-committed:0"}).exit_status;
  ASSERT_EQ(killed, 128 + SIGKILL);
  ASSERT_TRUE(SweepJournal::exists(out));
  const ProcessResult refused = sweep({"--reuse"});
  EXPECT_EQ(refused.exit_status, 2);
  EXPECT_THAT(refused.standard_error, HasSubstr("not reusing " + out.string() + ": it holds an interrupted sweep"));
  EXPECT_THAT(refused.standard_error, HasSubstr("continue it with --resume, or discard it with --restart"));
  const ProcessResult resumed = sweep({"--reuse", "--resume"});
  ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
  EXPECT_FALSE(SweepJournal::exists(out));
  expect_reused(sweep({"--reuse"}));
}

TEST_F(SweepReuse, ARunningSweepIsNotCalledInterrupted) {
  ASSERT_EQ(sweep({"--restart"}, {"HAZSIM_TEST_KILL_AT=results-committed:0"}).exit_status, 128 + SIGKILL);
  ASSERT_TRUE(SweepJournal::exists(out));
  {
    // This process holds the journal's lock as a running sweep does (a hook, no timing).
    const int held = ::open(SweepJournal::directory_of(out).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    ASSERT_GE(held, 0);
    ASSERT_EQ(::flock(held, LOCK_EX | LOCK_NB), 0);
    for (const std::vector<std::string>& options : {std::vector<std::string>{}, {"--resume"}, {"--restart"}}) {
      const ProcessResult refused = sweep(options);
      testing::expect_one_line_error(refused, "another hazsim sweep is writing to this directory now");
      EXPECT_THAT(refused.standard_error, Not(HasSubstr("interrupted sweep of"))) << options.size();
    }
    {
      const ProcessResult refused = sweep({"--reuse"});
      EXPECT_THAT(refused.standard_error, HasSubstr("not reusing " + out.string() + ": a sweep is running in it"));
      EXPECT_THAT(refused.standard_error, HasSubstr("another hazsim sweep is writing to this directory now"));
    }
    EXPECT_TRUE(SweepJournal::exists(out)); // --restart discarded nothing of the running sweep
    ::close(held);
  }
  // Released, it is an interrupted sweep again.
  EXPECT_THAT(sweep().standard_error, HasSubstr("continue it with --resume"));
}

TEST_F(SweepReuse, AnUnreadableResultsFileIsSimulatedAgain) {
  testing::write_text(out / "results.h5", "damaged");
  expect_simulated(sweep({"--reuse"}), "its results.h5 cannot be read");
  EXPECT_EQ(read_file(out / "results.h5"), results);
}

} // namespace
} // namespace hazsim
