// `mpirun -np N hazsim sweep|study` (distributed/, docs/mpi.md): the same bytes as one process
// for N = 1, 2, 3; a job killed (a rank other than 0, or rank 0 while it writes the journal)
// resumed by a job of the same or another N, or by one process; a rank that fails stops the job
// with one line naming it; commands that do not run across ranks refuse. The ranks share this
// machine's cores (--oversubscribe), each on one thread.
#ifdef HAZSIM_HAVE_MPI

#include "sweep_resume_support.hpp"

#include "hazsim/core/subprocess.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

namespace hazsim::testing {
namespace {

using ::testing::HasSubstr;

// `mpirun -np <ranks> hazsim <arguments>`, each rank on one OpenMP thread.
ProcessResult mpirun(int ranks, const std::vector<std::string>& arguments, const std::vector<std::string>& environment = {}) {
  std::vector<std::string> command{"env", "OMP_NUM_THREADS=1"};
  command.insert(command.end(), environment.begin(), environment.end());
  command.insert(command.end(), {HAZSIM_MPIEXEC, "--oversubscribe", "--allow-run-as-root", "-np", std::to_string(ranks),
                                 HAZSIM_CLI});
  command.insert(command.end(), arguments.begin(), arguments.end());
  return run_process(command);
}

// The lines hazsim itself printed on stderr (mpirun adds its own banners about the ranks).
std::vector<std::string> hazsim_lines(const std::string& standard_error) {
  std::vector<std::string> lines;
  std::stringstream text(standard_error);
  for (std::string line; std::getline(text, line);) {
    if (line.starts_with("hazsim:")) {
      lines.push_back(line);
    }
  }
  return lines;
}

// The resume tests' scenario (600 runs in twelve blocks of 50) and its sweep by one process.
class MpiSweep : public ::testing::Test {
protected:
  SmallInputs inputs;
  fs::path scenario = inputs.write_scenario(resume_scenario(inputs));
  fs::path reference = inputs.dir / "reference";

  void SetUp() override { ASSERT_EQ(sweep(inputs, scenario, reference).exit_status, 0); }
};

TEST_F(MpiSweep, OneTwoAndThreeRanksGiveTheBytesOfOneProcess) {
  for (const int ranks : {1, 2, 3}) {
    SCOPED_TRACE(fmt::format("{} ranks", ranks));
    const fs::path out = inputs.dir / fmt::format("ranks-{}", ranks);
    const ProcessResult result = mpirun(ranks, sweep_arguments(inputs, scenario, out));
    ASSERT_EQ(result.exit_status, 0) << result.standard_error;
    expect_same_results(reference, out);
    if (ranks > 1) {
      EXPECT_THAT(result.standard_output, HasSubstr(fmt::format("on {} MPI ranks ({} threads in all)", ranks, ranks)));
    }
  }
}

// results.h5's bytes do not depend on the block size either (results_file_test.cpp has one
// process's block sizes and threads): 3 ranks in blocks of 7 runs give one process's file.
TEST_F(MpiSweep, ThreeRanksInBlocksOfSevenGiveTheBytesOfOneProcess) {
  const fs::path out = inputs.dir / "ranks-3-blocks-7";
  const ProcessResult result = mpirun(3, sweep_arguments(inputs, scenario, out, {"--block-runs", "7"}));
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_TRUE(read_file(reference / "results.h5") == read_file(out / "results.h5")) << "results.h5 differs";
}

// Under an evolving hazard: 1, 2 and 3 ranks (blocks of 50, and of 7 on 3 ranks) give one process's
// bytes, and a job killed at rank 2's second block resumes to them.
TEST(MpiSweepUnderAnEvolvingHazard, RanksBlocksAndAResumeGiveTheBytesOfOneProcess) {
  const SmallInputs inputs{SmallInputs::kEveryLevel};
  const fs::path scenario = inputs.write_scenario(resume_scenario(inputs, 600, SmallInputs::kClosingHazard));
  const fs::path reference = inputs.dir / "reference";
  ASSERT_EQ(sweep(inputs, scenario, reference).exit_status, 0);
  for (const auto& [ranks, block_runs] : std::vector<std::pair<int, std::string>>{{2, "50"}, {3, "50"}, {3, "7"}}) {
    SCOPED_TRACE(fmt::format("{} ranks, blocks of {}", ranks, block_runs));
    const fs::path out = inputs.dir / fmt::format("ranks-{}-blocks-{}", ranks, block_runs);
    const ProcessResult result = mpirun(ranks, sweep_arguments(inputs, scenario, out, {"--block-runs", block_runs}));
    ASSERT_EQ(result.exit_status, 0) << result.standard_error;
    EXPECT_TRUE(read_file(reference / "results.h5") == read_file(out / "results.h5")) << "results.h5 differs";
  }
  const fs::path killed = inputs.dir / "killed";
  EXPECT_NE(mpirun(3, sweep_arguments(inputs, scenario, killed), {"HAZSIM_TEST_KILL_AT=rank2-block:1"}).exit_status, 0);
  ASSERT_TRUE(SweepJournal::exists(killed));
  const ProcessResult resumed = mpirun(3, sweep_arguments(inputs, scenario, killed, {"--resume"}));
  ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
  expect_same_results(reference, killed);
}

// SIGKILL of rank 2 once it has simulated its second block and written its shard, before it tells
// rank 0: the job ends, the journal holds whole blocks only, and the same job resumes it to the
// bytes of one process. Then SIGKILL of whichever rank writes block 3's shard, with the shard
// still under its temporary name: the resumed job removes the temporary and simulates block 3 again.
TEST_F(MpiSweep, AKilledRankLeavesAJournalThatResumes) {
  const fs::path out = inputs.dir / "rank-killed";
  const ProcessResult killed = mpirun(3, sweep_arguments(inputs, scenario, out), {"HAZSIM_TEST_KILL_AT=rank2-block:1"});
  EXPECT_NE(killed.exit_status, 0);
  EXPECT_FALSE(fs::exists(out / "results.h5"));
  ASSERT_TRUE(SweepJournal::exists(out)) << killed.standard_error;
  const ProcessResult resumed = mpirun(3, sweep_arguments(inputs, scenario, out, {"--resume"}));
  ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
  expect_same_results(reference, out);

  const fs::path torn = inputs.dir / "shard-torn";
  EXPECT_NE(mpirun(3, sweep_arguments(inputs, scenario, torn), {"HAZSIM_TEST_KILL_AT=block-temporary:3"}).exit_status, 0);
  ASSERT_TRUE(SweepJournal::exists(torn));
  const std::vector<fs::path> kept = block_files(torn);
  EXPECT_TRUE(std::none_of(kept.begin(), kept.end(), [](const fs::path& file) {
    return file.filename() == "block-0000000000150.h5";
  })) << "block 3 was never renamed into place";
  const auto temporaries = std::count_if(fs::directory_iterator(SweepJournal::directory_of(torn)), fs::directory_iterator(),
                                         [](const fs::directory_entry& entry) {
                                           return entry.path().filename().string().find(".tmp-") != std::string::npos;
                                         });
  EXPECT_GE(temporaries, 1) << "the torn shard's temporary";
  const ProcessResult again = mpirun(2, sweep_arguments(inputs, scenario, torn, {"--resume"}));
  ASSERT_EQ(again.exit_status, 0) << again.standard_error;
  expect_same_results(reference, torn);
}

// A journal is the same whoever wrote it. With records "none", rank 0 writes every file of it: a
// job of 3 ranks killed while rank 0 commits its fifth block goes on with 2 ranks, killed again
// at the ninth, then with one process. With records "all" the ranks write their blocks' shards
// themselves, ahead of rank 0's commits: a job killed at rank 0's fifth commit leaves at least
// five, which 2 ranks go on from. One process's journal goes on with 3 ranks.
TEST_F(MpiSweep, AnyNumberOfRanksResumesAnyJournal) {
  const std::vector<std::string> none{"--records", "none"};
  const std::vector<std::string> none_resumed{"--records", "none", "--resume"};
  const fs::path none_reference = inputs.dir / "reference-none";
  ASSERT_EQ(sweep(inputs, scenario, none_reference, none).exit_status, 0);
  const fs::path out = inputs.dir / "three-two-one";
  EXPECT_NE(mpirun(3, sweep_arguments(inputs, scenario, out, none), {"HAZSIM_TEST_KILL_AT=block-committed:4"}).exit_status,
            0);
  ASSERT_EQ(block_files(out).size(), 1u) << "the checkpoint after block 4";
  EXPECT_NE(mpirun(2, sweep_arguments(inputs, scenario, out, none_resumed), {"HAZSIM_TEST_KILL_AT=block-committed:8"})
                .exit_status,
            0);
  const ProcessResult alone = sweep(inputs, scenario, out, none_resumed);
  ASSERT_EQ(alone.exit_status, 0) << alone.standard_error;
  EXPECT_THAT(alone.standard_output, HasSubstr("resumed at run 450"));
  expect_same_results(none_reference, out);

  const fs::path shards = inputs.dir / "shards";
  EXPECT_NE(mpirun(3, sweep_arguments(inputs, scenario, shards), {"HAZSIM_TEST_KILL_AT=block-committed:4"}).exit_status, 0);
  EXPECT_GE(block_files(shards).size(), 5u) << "the blocks rank 0 committed, and the shards written ahead of it";
  const ProcessResult two = mpirun(2, sweep_arguments(inputs, scenario, shards, {"--resume"}));
  ASSERT_EQ(two.exit_status, 0) << two.standard_error;
  EXPECT_THAT(two.standard_output, ::testing::ContainsRegex("resumed at run (2[5-9]|[3-6][0-9])0"));
  expect_same_results(reference, shards);

  const fs::path other = inputs.dir / "one-three";
  EXPECT_EQ(sweep(inputs, scenario, other, {}, {"HAZSIM_TEST_KILL_AT=block-committed:2"}).exit_status, kKilled);
  const ProcessResult three = mpirun(3, sweep_arguments(inputs, scenario, other, {"--resume"}));
  ASSERT_EQ(three.exit_status, 0) << three.standard_error;
  EXPECT_THAT(three.standard_output, HasSubstr("resumed at run 150"));
  expect_same_results(reference, other);
}

// A rank whose inputs differ from rank 0's (here rank 2 is given other --runs, MPMD style) stops
// the job: one line from hazsim, naming the rank, exit status 2, and no results (the blocks saved
// before the failed one, if any, stay in the journal).
TEST_F(MpiSweep, ARankThatFailsStopsTheJobWithOneLineNamingIt) {
  const fs::path out = inputs.dir / "differs";
  std::vector<std::string> arguments = sweep_arguments(inputs, scenario, out);
  arguments.emplace_back(":");
  arguments.insert(arguments.end(), {"-np", "1", HAZSIM_CLI});
  const std::vector<std::string> other = sweep_arguments(inputs, scenario, out, {"--runs", "601"});
  arguments.insert(arguments.end(), other.begin(), other.end());
  const ProcessResult result = mpirun(2, arguments);
  EXPECT_EQ(result.exit_status, 2) << result.standard_error;
  const std::vector<std::string> lines = hazsim_lines(result.standard_error);
  ASSERT_EQ(lines.size(), 1u) << result.standard_error;
  EXPECT_THAT(lines[0], ::testing::StartsWith("hazsim: error: rank 2: its inputs differ from rank 0's"));
  EXPECT_FALSE(fs::exists(out / "results.h5"));
}

// A signal to mpirun while rank 0 is saving block 1 (its journal writer held there until the
// signal reaches it); the stopped job is finished by a job of another N, to the bytes of one
// process. The window of blocks out (three per rank) keeps the job from finishing meanwhile.
class MpiStop : public MpiSweep {
protected:
  // Starts 3 ranks on `out`, sends mpirun `signal` once rank 0 is paused; stderr as it ended.
  std::string stopped_by(int signal, const fs::path& out) {
    const fs::path errors = inputs.dir / ("signal-" + std::to_string(signal) + ".txt");
    const fs::path paused = inputs.dir / ("paused-" + std::to_string(signal));
    BackgroundSweep job(sweep_arguments(inputs, scenario, out), errors,
                        {"/usr/bin/env", "OMP_NUM_THREADS=1", HAZSIM_MPIEXEC, "--oversubscribe", "--allow-run-as-root",
                         "-np", "3"},
                        testing::pause_at("block-committed:1", paused));
    EXPECT_TRUE(testing::wait_until_paused(job, paused)) << read_file(errors);
    job.signal(signal);
    EXPECT_NE(job.wait(), 0);
    return read_file(errors);
  }

  void expect_resumed_by_two_ranks(const fs::path& out) {
    EXPECT_FALSE(fs::exists(out / "results.h5"));
    ASSERT_TRUE(SweepJournal::exists(out));
    EXPECT_GE(block_files(out).size(), 2u);
    const ProcessResult resumed = mpirun(2, sweep_arguments(inputs, scenario, out, {"--resume"}));
    ASSERT_EQ(resumed.exit_status, 0) << resumed.standard_error;
    expect_same_results(reference, out);
  }
};

// SIGUSR1, which mpirun passes on to every rank at once and then lets the job end by itself: every
// rank gives up its block, rank 0 saves what was back and says how far it got and how to go on.
TEST_F(MpiStop, SigusrOneStopsTheJobBetweenBlocksSayingHowToGoOn) {
  const fs::path out = inputs.dir / "usr1";
  const std::string message = stopped_by(SIGUSR1, out);
  EXPECT_THAT(message, HasSubstr("hazsim: stopped by SIGUSR1 after ")) << message;
  EXPECT_THAT(message, HasSubstr(" mpirun -np 3 ")) << "the resume line is a job's";
  EXPECT_THAT(message, HasSubstr("--resume"));
  expect_resumed_by_two_ranks(out);
}

// SIGTERM (what Ctrl-C and a batch system's time limit send): mpirun sends the ranks SIGCONT at
// once, SIGTERM a second later and SIGKILL a second after that (OpenMPI's odls_base_sigkill_timeout,
// docs/mpi.md), and shows no more of the ranks' output; the journal is whole.
TEST_F(MpiStop, SigtermLeavesAJournalThatResumes) {
  const fs::path out = inputs.dir / "term";
  (void)stopped_by(SIGTERM, out);
  expect_resumed_by_two_ranks(out);
}

TEST_F(MpiSweep, CommandsThatDoNotRunAcrossRanksRefuse) {
  const ProcessResult result = mpirun(2, {"planners"});
  EXPECT_EQ(result.exit_status, 2);
  const std::vector<std::string> lines = hazsim_lines(result.standard_error);
  ASSERT_EQ(lines.size(), 1u) << result.standard_error;
  EXPECT_THAT(lines[0], HasSubstr("`hazsim planners` does not run across MPI ranks"));
  EXPECT_EQ(result.standard_output, "");
}

// A study: every member's blocks spread over the ranks; study.csv and every results.h5 are the
// bytes of the study run by one process.
TEST(MpiStudy, ThreeRanksGiveTheStudyOfOneProcess) {
  SmallInputs inputs;
  inputs.write_scenario(inputs.scenario_text(), "base.toml");
  const fs::path family = inputs.write_scenario(R"(name = "tiny"
base = "base.toml"
count = 3
runs = 200

[generator]
kind = "random-segments"
seed = 3
intact_probability = 0.4

[[variants]]
name = "range-2"
sensing_range = 2
)",
                                                "family.toml");
  const auto study = [&](const fs::path& out) {
    return std::vector<std::string>{"study",          family.string(),      "--out",          out.string(),
                                    "--dataset",      inputs.files.dataset, "--language-cache", inputs.files.language_cache,
                                    "--vision-cache", inputs.files.vision_cache, "--quiet"};
  };
  // The same output directory for both: results.h5 records the scenario files' paths.
  const fs::path out = inputs.dir / "study";
  const ProcessResult single = run_hazsim(study(out), {"OMP_NUM_THREADS=1"});
  ASSERT_EQ(single.exit_status, 0) << single.standard_error;
  const fs::path alone = inputs.dir / "alone";
  fs::rename(out, alone);
  const ProcessResult job = mpirun(3, study(out));
  ASSERT_EQ(job.exit_status, 0) << job.standard_error;
  EXPECT_EQ(read_file(alone / "study.csv"), read_file(out / "study.csv"));
  EXPECT_EQ(read_file(alone / "study_gains.csv"), read_file(out / "study_gains.csv"));
  EXPECT_EQ(read_file(alone / "study_claims.csv"), read_file(out / "study_claims.csv"));
  int members = 0;
  for (const auto& entry : fs::directory_iterator(alone / "sweeps")) {
    const fs::path name = entry.path().filename();
    EXPECT_TRUE(read_file(entry.path() / "results.h5") == read_file(out / "sweeps" / name / "results.h5"))
        << name << ": results.h5 differs";
    EXPECT_EQ(read_file(entry.path() / "summary.csv"), read_file(out / "sweeps" / name / "summary.csv")) << name;
    ++members;
  }
  EXPECT_EQ(members, 6);
}

} // namespace
} // namespace hazsim::testing

#endif // HAZSIM_HAVE_MPI
