// The Monte Carlo engine: bit-identical results on any thread count and block size, paired
// worlds, replays equal to the sweep, results.h5 and the summaries.

#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/engine/metric_row.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include "metered_planner.hpp"
#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::SmallInputs;

// Keeps every record, in run order.
class RecordingSink final : public SweepSink {
public:
  void write_block(const RunBlock& block) override {
    EXPECT_EQ(block.first_run, runs);
    records.insert(records.end(), block.records.begin(), block.records.end());
    starts.insert(starts.end(), block.starts.begin(), block.starts.end());
    metrics.insert(metrics.end(), block.metrics.begin(), block.metrics.end());
    runs += block.runs;
  }
  std::vector<MissionRecord> records;
  std::vector<VertexIndex> starts;
  std::vector<double> metrics; //!< the blocks' metric rows, one after the other
  std::uint64_t runs = 0;
};

class SweepTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  //! The small scenario with 300 runs; `starts` replaces its start line.
  std::unique_ptr<LoadedExperiment> load(const std::string& starts = "start = \"s\"") {
    std::string text = inputs.scenario_text();
    text.replace(text.find("start = \"s\""), std::string("start = \"s\"").size(), starts);
    return load_experiment(inputs.write_scenario(text), inputs.files, registry, {.runs = 300});
  }

  RecordingSink sweep(const Experiment& experiment, int threads, std::uint64_t block_runs = 0) {
#ifdef _OPENMP
    omp_set_num_threads(threads);
#else
    (void)threads;
#endif
    RecordingSink sink;
    SweepOptions options;
    options.sink = &sink;
    options.block_runs = block_runs;
    run_sweep(experiment, registry, options);
    return sink;
  }

  void TearDown() override {
#ifdef _OPENMP
    omp_set_num_threads(omp_get_num_procs());
#endif
  }
};

bool bitwise_equal(const MissionRecord& a, const MissionRecord& b) {
  return a.end == b.end && a.steps == b.steps && a.replans == b.replans && a.final_vertex == b.final_vertex &&
         std::memcmp(&a.time, &b.time, sizeof(double)) == 0 &&
         std::memcmp(&a.path_length, &b.path_length, sizeof(double)) == 0;
}

TEST_F(SweepTest, ThreadsAndBlocksDoNotChangeAnyRecord) {
  const auto loaded = load("start = [\"s\", \"a\", \"b\", \"d\"]\nexits = [\"e\", \"d\"]");
  const Experiment& experiment = *loaded->experiment;
  const RecordingSink one = sweep(experiment, 1);
  const RecordingSink two = sweep(experiment, 2, 7);
  const RecordingSink four = sweep(experiment, 4, 300);
  ASSERT_EQ(one.records.size(), 300u * experiment.cells().size());
  for (const RecordingSink* other : {&two, &four}) {
    ASSERT_EQ(other->records.size(), one.records.size());
    for (std::size_t i = 0; i < one.records.size(); ++i) {
      ASSERT_TRUE(bitwise_equal(one.records[i], other->records[i])) << "record " << i;
    }
    EXPECT_EQ(other->starts, one.starts);
  }
}

// The same under an evolving hazard with closures, told to the forecast planner: its timeline and
// closures are drawn per run, so no thread or block sees another's fire.
TEST_F(SweepTest, ThreadsAndBlocksDoNotChangeAnyRecordUnderAnEvolvingHazard) {
  const SmallInputs every_level{SmallInputs::kEveryLevel};
  std::string text = every_level.scenario_text(SmallInputs::kPlanners, SmallInputs::kClosingHazard);
  text.replace(text.find("start = \"s\""), std::string("start = \"s\"").size(), "start = [\"s\", \"a\", \"b\", \"d\"]");
  const auto loaded = load_experiment(every_level.write_scenario(text), every_level.files, registry, {.runs = 300});
  const Experiment& experiment = *loaded->experiment;
  const RecordingSink one = sweep(experiment, 1);
  ASSERT_EQ(one.records.size(), 300u * experiment.cells().size());
  EXPECT_TRUE(std::any_of(one.records.begin(), one.records.end(),
                          [](const MissionRecord& r) { return r.end == MissionEnd::trapped; }))
      << "the closures trap some missions";
  for (const RecordingSink& other : {sweep(experiment, 2, 7), sweep(experiment, 4, 300), sweep(experiment, 2, 1)}) {
    ASSERT_EQ(other.records.size(), one.records.size());
    for (std::size_t i = 0; i < one.records.size(); ++i) {
      ASSERT_TRUE(bitwise_equal(one.records[i], other.records[i])) << "record " << i;
    }
  }
  // …and a replay is the sweep's mission.
  for (std::size_t c = 0; c < experiment.cells().size(); ++c) {
    for (std::uint64_t run : {0u, 123u, 299u}) {
      EXPECT_TRUE(bitwise_equal(replay_mission(experiment, registry, c, run), one.records[run * experiment.cells().size() + c]))
          << experiment.cell_name(c) << " run " << run;
    }
  }
}

// The same with planners that report per-run metrics (the test's random walk and hindsight, whose
// worlds are sampled from its own streams): every metric, bit for bit, and the records beside them.
TEST_F(SweepTest, ThreadsAndBlocksDoNotChangeAnyMetric) {
  testing::register_metered_planner(registry);
  const auto loaded = load_experiment(
      inputs.write_scenario(inputs.scenario_text(std::string(SmallInputs::kPlanners) + testing::kMeteredPlanner +
                                                 "\n[[planners]]\nname = \"hindsight\"\nsamples = 3\nunknown = "
                                                 "\"pools\"\nmodalities = [\"VL-2\"]\n")),
      inputs.files, registry, {.runs = 300});
  const Experiment& experiment = *loaded->experiment;
  const MetricRow row = MetricRow::of(experiment);
  ASSERT_EQ(row.width(), 4 * 3 + 2 * 2u); // metered: 2 modalities × 2 τ × 3; hindsight: 2 τ × 2
  const RecordingSink one = sweep(experiment, 1);
  ASSERT_EQ(one.metrics.size(), 300 * row.width());
  for (const RecordingSink& other : {sweep(experiment, 2, 7), sweep(experiment, 4, 300)}) {
    ASSERT_EQ(other.metrics.size(), one.metrics.size());
    EXPECT_EQ(std::memcmp(other.metrics.data(), one.metrics.data(), one.metrics.size() * sizeof(double)), 0);
    ASSERT_EQ(other.records.size(), one.records.size());
    for (std::size_t i = 0; i < one.records.size(); ++i) {
      ASSERT_TRUE(bitwise_equal(one.records[i], other.records[i])) << "record " << i;
    }
  }
  // Each cell's row holds what its mission reported, as a replay reports it.
  const std::size_t cells = experiment.cells().size();
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::uint64_t run : {0u, 150u, 299u}) {
      std::vector<double> replayed;
      replay_mission(experiment, registry, c, run, nullptr, &replayed);
      const std::vector<double> swept(one.metrics.begin() + static_cast<std::ptrdiff_t>(run * row.width() + row.offset[c]),
                                      one.metrics.begin() + static_cast<std::ptrdiff_t>(run * row.width() + row.offset[c + 1]));
      EXPECT_EQ(swept, replayed) << experiment.cell_name(c) << " run " << run;
    }
  }
}

TEST_F(SweepTest, EveryCellOfARunSharesItsWorld) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  const RecordingSink sink = sweep(experiment, 2);
  const std::size_t cells = experiment.cells().size();
  // Risk-aware without sensing and the hop-count baseline make the same choices, so in the same
  // world they must have the same outcome run by run — only paired worlds give that.
  for (std::size_t c = 0; c < cells; ++c) {
    const auto baseline = experiment.baseline_cell(c);
    if (!baseline || experiment.cells()[c].modality.kind != ModalityKind::no_sensor) {
      continue;
    }
    for (std::uint64_t run = 0; run < sink.runs; ++run) {
      ASSERT_EQ(sink.records[run * cells + c], sink.records[run * cells + *baseline]) << "run " << run;
    }
  }
}

TEST_F(SweepTest, AReplayIsTheSweepsMission) {
  const auto loaded = load("start = [\"s\", \"a\", \"b\"]");
  const Experiment& experiment = *loaded->experiment;
  const RecordingSink sink = sweep(experiment, 2);
  const std::size_t cells = experiment.cells().size();
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::uint64_t run : {0u, 1u, 17u, 123u, 299u}) {
      std::vector<TraceEntry> trace;
      const MissionRecord replay = replay_mission(experiment, registry, c, run, &trace);
      EXPECT_TRUE(bitwise_equal(replay, sink.records[run * cells + c])) << experiment.cell_name(c) << " run " << run;
      EXPECT_FALSE(trace.empty());
      // Without a trace (as the sweep runs it) the replay is the same too: tracing changes nothing.
      EXPECT_TRUE(bitwise_equal(replay_mission(experiment, registry, c, run), sink.records[run * cells + c]));
    }
  }
}

TEST_F(SweepTest, TotalsAndStatisticsAgreeWithTheRecords) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  RecordingSink sink;
  SweepOptions options;
  options.sink = &sink;
  std::vector<std::uint64_t> progress;
  options.progress = [&](const SweepProgress& p) { progress.push_back(p.runs_done); };
  const SweepOutcome outcome = run_sweep(experiment, registry, options);
  EXPECT_EQ(progress.back(), 300u);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));
  const std::size_t cells = experiment.cells().size();
  const auto summaries = summarise_cells(experiment, outcome);
  for (std::size_t c = 0; c < cells; ++c) {
    std::uint64_t successes = 0;
    for (std::uint64_t run = 0; run < 300; ++run) {
      successes += sink.records[run * cells + c].success() ? 1 : 0;
    }
    EXPECT_EQ(outcome.totals[c].successes, successes);
    EXPECT_EQ(outcome.totals[c].runs, 300u);
    EXPECT_EQ(summaries[c].interval.low, wilson_interval(successes, 300).low);
    // The anytime-valid interval: from the same counts, and the wider of the two.
    EXPECT_EQ(summaries[c].sequence.high, rate_confidence_sequence(successes, 300).high);
    EXPECT_LE(summaries[c].sequence.low, summaries[c].interval.low);
    EXPECT_GE(summaries[c].sequence.high, summaries[c].interval.high);
    if (summaries[c].baseline) {
      const PairedCounts& paired = outcome.totals[c].versus_baseline;
      EXPECT_EQ(paired.total(), 300u);
      EXPECT_EQ(paired.both + paired.only_cell, successes);
      EXPECT_NEAR(summaries[c].versus_baseline.difference,
                  summaries[c].rate - summaries[*summaries[c].baseline].rate, 1e-12);
    }
  }
  const std::string csv = summary_csv(experiment, summaries);
  EXPECT_THAT(csv, StartsWith("planner,modality,tau,runs,successes,rate,ci_low,ci_high,cs_low,cs_high,vision_source\n"
                              "risk-aware,no-sensor,2,300,"));
  EXPECT_THAT(csv, HasSubstr(",surrogate\n")); // the synthetic vision cache says it is a surrogate
  EXPECT_THAT(summary_markdown(experiment, summaries), HasSubstr("SURROGATE"));
  EXPECT_THAT(summary_text(experiment, summaries), HasSubstr("risk-aware VL-2"));
}

TEST_F(SweepTest, ResultsFileHoldsRunsCellsMapAndProvenance) {
  const auto loaded = load();
  const Experiment& experiment = *loaded->experiment;
  const auto file = inputs.dir / "out" / "results.h5";
  SweepOutcome outcome;
  {
    ResultsWriter writer(file, experiment);
    SweepOptions options;
    options.sink = &writer;
    options.block_runs = 64; // 300 runs: blocks of 64, 64, 64, 64, 44
    outcome = run_sweep(experiment, registry, options);
    EXPECT_FALSE(std::filesystem::exists(file)); // nothing in place before the sweep is complete
    writer.finish(summarise_cells(experiment, outcome));
  }
  const h5::Node root = h5::Node::open_file(file);
  h5::require_layout(root, kResultsFiletype, kResultsVersion);
  EXPECT_EQ(root.string_attribute("vision_source"), "surrogate");
  EXPECT_EQ(root.int_attribute("runs"), 300);
  EXPECT_THAT(root.string_attribute("scenario_text"), HasSubstr("name = \"small\""));
  EXPECT_EQ(root.string_attribute("provenance_inputs_key"), sweep_inputs_key(experiment));
  const std::size_t cells = experiment.cells().size();
  const auto success = root.group("runs").read_shaped<std::uint8_t>("success", {300, cells});
  const auto successes = root.group("cells").read_shaped<std::uint64_t>("successes", {cells});
  for (std::size_t c = 0; c < cells; ++c) {
    std::uint64_t total = 0;
    for (std::size_t run = 0; run < 300; ++run) {
      total += success[run * cells + c];
    }
    EXPECT_EQ(total, successes[c]);
    EXPECT_EQ(total, outcome.totals[c].successes);
  }
  EXPECT_EQ(root.group("cells").read_strings("modality")[1], "no-sensor");
  EXPECT_EQ(root.group("map").read_strings("id").size(), 5u);
  EXPECT_EQ(root.group("runs").shape("start"), (std::vector<hsize_t>{300}));
  EXPECT_FALSE(root.group("runs").has("metrics")) << "no planner here declares metrics";
}

TEST_F(SweepTest, AFailedSweepLeavesNoResultsFile) {
  const auto loaded = load();
  const auto file = inputs.dir / "failed" / "results.h5";
  {
    ResultsWriter writer(file, *loaded->experiment);
    // The writer goes out of scope without finish(): the sweep was interrupted.
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  EXPECT_TRUE(std::filesystem::is_empty(inputs.dir / "failed"));
}

// Fails the missions of some runs, chosen by its random stream (keyed by run and step), so which
// runs fail is fixed but unknown to the sweep.
class SometimesFailingPlanner final : public Planner {
public:
  VertexIndex next_vertex(const PlanningQuery& query) override {
    if (query.step == 0 && query.random.uniform() < 0.02) {
      throw PlannerError("sometimes-failing: this run fails");
    }
    return query.graph.arc(query.graph.out_arcs(query.current).front()).target;
  }
};

TEST_F(SweepTest, AFailureStopsAtTheSameBlockWithTheSameErrorOnAnyThreads) {
  registry.add("sometimes-failing", "fails some runs", {},
               [](const PlannerParameters&) { return std::make_unique<SometimesFailingPlanner>(); });
  const auto loaded = load_experiment(
      inputs.write_scenario(inputs.scenario_text("[[planners]]\nname = \"sometimes-failing\"\nmodalities = [\"no-sensor\"]\n")),
      inputs.files, registry, {.runs = 300});
  const Experiment& experiment = *loaded->experiment;
  std::uint64_t failing = 0; // the lowest run that fails
  for (bool failed = false; !failed; failing += failed ? 0 : 1) {
    ASSERT_LT(failing, 300u) << "no run fails: the test needs one";
    for (std::size_t cell = 0; cell < experiment.cells().size() && !failed; ++cell) {
      try {
        replay_mission(experiment, registry, cell, failing);
      } catch (const PlannerError&) {
        failed = true;
      }
    }
  }
  ASSERT_GT(failing, 7u); // so that some blocks come before it
  for (const auto& [threads, block_runs] : std::vector<std::pair<int, std::uint64_t>>{{1, 7}, {2, 7}, {2, 3}, {4, 5}}) {
#ifdef _OPENMP
    omp_set_num_threads(threads);
#endif
    RecordingSink sink;
    SweepOptions options;
    options.sink = &sink;
    options.block_runs = block_runs;
    try {
      run_sweep(experiment, registry, options);
      ADD_FAILURE() << "the sweep did not fail";
    } catch (const PlannerError& error) {
      EXPECT_THAT(error.what(), HasSubstr("sometimes-failing: this run fails"));
    }
    // Every block that ends before the failing run is handed on, and none after.
    EXPECT_EQ(sink.runs, failing / block_runs * block_runs) << threads << " threads, blocks of " << block_runs;
  }
}

TEST(SweepBlocks, AboutTwentyBlocksBoundedInSize) {
  EXPECT_EQ(sweep_block_runs(1000, 0), 50u);
  EXPECT_EQ(sweep_block_runs(7, 0), 1u);
  EXPECT_EQ(sweep_block_runs(1'000'000'000, 0), 1u << 15);
  EXPECT_EQ(sweep_block_runs(10, 64), 10u);
}

} // namespace
} // namespace hazsim
