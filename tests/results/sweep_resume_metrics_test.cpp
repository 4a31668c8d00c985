// Resumable sweeps with planners' per-run metrics: the journal's blocks carry the metric columns,
// and a sweep killed or stopped, then resumed on another thread count, writes the same results.h5,
// byte for byte, as an unbroken one (sweep_resume_test.cpp does the same without metrics).

#include "hazsim/engine/mission.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/results/metric_columns_io.hpp"
#include "hazsim/results/resumable_sweep.hpp"
#include "hazsim/scenario/experiment_loader.hpp"

#include "metered_planner.hpp"
#include "sim_fixtures.hpp"
#include "sweep_resume_support.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <regex>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using testing::expect_same_results;
using testing::kKilled;
using testing::resume_scenario;
using testing::SmallInputs;
using testing::sweep;

void threads(int count) {
#ifdef _OPENMP
  omp_set_num_threads(count);
#else
  (void)count;
#endif
}

// The thread count the tests' main sets up: every processor.
int all_processors() {
#ifdef _OPENMP
  return omp_get_num_procs();
#else
  return 1;
#endif
}

// A planner with per-run metrics (hindsight: `decisions`, `contested`): its columns are in the
// journal's blocks, and a sweep killed at a block, resumed on another thread count, ends identical.
TEST(SweepResumeMetrics, KilledAtBlocksAndResumedOnOtherThreadsIsIdentical) {
  SmallInputs inputs;
  const fs::path scenario = inputs.write_scenario(
      resume_scenario(inputs) + "\n[[planners]]\nname = \"hindsight\"\nsamples = 3\nunknown = \"pools\"\n"
                                "modalities = [\"VL-2\", \"no-sensor\"]\n");
  const fs::path reference = inputs.dir / "reference";
  ASSERT_EQ(sweep(inputs, scenario, reference, {"--threads", "1"}).exit_status, 0);
  const h5::Node metrics = h5::Node::open_file(reference / "results.h5").group("runs").group("metrics");
  EXPECT_EQ(metrics.group("14").string_attribute("names"), "decisions,contested"); // the first hindsight cell
  EXPECT_EQ(metrics.group("14").shape("contested"), (std::vector<hsize_t>{600}));
  for (const std::string point : {"block-committed:3", "block-temporary:7", "results-temporary:0"}) {
    SCOPED_TRACE(point);
    const fs::path out = inputs.dir / ("killed-" + std::regex_replace(point, std::regex(":"), "-"));
    EXPECT_EQ(sweep(inputs, scenario, out, {"--threads", "1"}, {"HAZSIM_TEST_KILL_AT=" + point}).exit_status, kKilled);
    const ProcessResult resumed = sweep(inputs, scenario, out, {"--resume", "--threads", "2"});
    ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
    expect_same_results(reference, out);
  }
}

// In the library, with the test planner's metrics: a sweep stopped after its first block and
// resumed on two threads writes the same results.h5, byte for byte, as an unbroken one on one.
TEST(SweepResumeMetrics, StoppedInTheLibraryAndResumedWritesTheSameBytes) {
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  testing::register_metered_planner(registry);
  const auto loaded = load_experiment(inputs.write_scenario(resume_scenario(inputs, 300) + testing::kMeteredPlanner),
                                      inputs.files, registry);
  const Experiment& experiment = *loaded->experiment;
  ResumableSweepOptions options;
  options.block_runs = 30;
  options.directory = inputs.dir / "unbroken";
  threads(1);
  ASSERT_FALSE(run_resumable_sweep(experiment, registry, options).interrupted());
  std::atomic<bool> stop{true};
  options.directory = inputs.dir / "stopped";
  options.stop_requested = &stop;
  threads(2);
  const ResumableSweepOutcome stopped = run_resumable_sweep(experiment, registry, options);
  ASSERT_TRUE(stopped.interrupted());
  EXPECT_EQ(stopped.sweep.runs_done, 30u);
  options.stop_requested = nullptr;
  options.policy = JournalPolicy::resume;
  const ResumableSweepOutcome resumed = run_resumable_sweep(experiment, registry, options);
  threads(all_processors());
  EXPECT_EQ(resumed.resumed_at, 30u);
  expect_same_results(inputs.dir / "unbroken", inputs.dir / "stopped");
  // What the journal carried is what the missions reported.
  const std::vector<double> draws = read_metric_column(resumed.results, 17, "draws");
  for (std::uint64_t run : {0u, 29u, 30u, 299u}) {
    std::vector<double> replayed;
    replay_mission(experiment, registry, 17, run, nullptr, &replayed);
    EXPECT_EQ(draws.at(run), replayed.at(1)) << "run " << run;
  }
}

} // namespace
} // namespace hazsim
