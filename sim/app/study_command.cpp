// `hazsim study FAMILY.toml`: every scenario of a family, every variant, swept (study/study.hpp),
// then study.csv, study_gains.csv, study_claims.csv and study.md. Ctrl-C stops it after the
// current block; the same command continues it.

#include "commands.hpp"
#include "experiment_options.hpp"
#include "mpi_ranks.hpp"
#include "continue_hint.hpp"

#include "hazsim/core/paths.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/io/toml_table_reader.hpp"
#include "hazsim/session/planner_session.hpp"
#include "hazsim/session/study_file.hpp"
#include "hazsim/session/thread_count.hpp"
#include "hazsim/study/leaderboard.hpp"
#include "hazsim/study/leaderboard_report.hpp"
#include "hazsim/study/study.hpp"
#include "hazsim/study/study_report.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <unistd.h>

namespace hazsim::cli {
namespace {

struct StudyCommandOptions {
  std::string family;
  std::string output;
  ExperimentFiles files;
  PlannerSources planners;
  int threads = 0;
  std::uint64_t runs = 0;  // leaderboards: replaces the file's runs
  std::uint32_t count = 0; // leaderboards: at most this many scenarios per family
  std::optional<double> precision;       // every scenario's key precision
  std::optional<std::uint64_t> max_runs; // its key max_runs
  std::vector<std::string> comparisons;  // its key compare
  bool restart = false;
  bool quiet = false;
};

void print_gains(const StudyOutcome& outcome) {
  fmt::print("gain over the baseline (points, mean over τ), across scenarios, and the share of the oracle's "
             "headroom:\n");
  const std::vector<GainDistribution> gains = gain_distributions(outcome);
  std::vector<const GainDistribution*> rows;
  for (const GainDistribution& g : gains) {
    rows.push_back(&g);
  }
  fmt::print("{}", table_text(study_gains_table(rows), "  "));
}

[[noreturn]] void stopped(const std::filesystem::path& directory) {
  fmt::print(stderr, "hazsim: study stopped by {}; finished sweeps are kept in {}\n",
             stop_signal_name(), directory.string());
  fmt::print(stderr, "hazsim: to continue: {}\n", this_command_line({"--restart"}, ""));
  throw CommandExit{128 + (stop_signal.load() == 0 ? SIGINT : stop_signal.load())};
}

// A rank other than 0 of an MPI job: each block rank 0 sends names the generated scenario it
// belongs to (rank 0 wrote it); the rank loads it as rank 0 does (sweep_study_member) and keeps
// the latest one.
void serve(const StudyCommandOptions& options, const PlannerRegistry& registry) {
  std::filesystem::path loaded_file;
  std::unique_ptr<LoadedExperiment> loaded;
  const StopOnSignals stop_on_signals;
  serve_rank_zero([&](const std::filesystem::path& scenario_file) {
    if (!loaded || loaded_file != scenario_file) {
      loaded.reset();
      loaded = load_experiment(scenario_file, options.files, registry, {.records = RecordsMode::all});
      loaded_file = scenario_file;
    }
    return ResolvedSweep{*loaded->experiment, registry};
  });
}

void print_leaderboard(const LeaderboardSpec& spec, const LeaderboardOutcome& outcome) {
  fmt::print("gap closed between {} and its oracle, mean over τ (planner × modality per set):\n", spec.reference);
  std::vector<const LeaderboardRow*> means;
  for (const LeaderboardRow& row : outcome.rows) {
    if (row.tau == 0 && row.gap_closed && row.modality != "oracle") {
      means.push_back(&row);
    }
  }
  fmt::print("{}", table_text(leaderboard_table(means, spec.reference, true), "  "));
  fmt::print("leaderboard of {} sweeps ({} simulated, {} reused){}\n", outcome.simulated + outcome.reused,
             outcome.simulated, outcome.reused,
             outcome.vision_source == "surrogate" ? "; vision from the SURROGATE CNN" : "");
  fmt::print("leaderboard: {}\n             {}\n", outcome.markdown.string(), outcome.csv.string());
}

void print_study(const StudyOutcome& outcome) {
  print_gains(outcome);
  fmt::print("study of {} sweeps ({} simulated, {} reused){}\n", outcome.members.size(), outcome.simulated,
             outcome.reused, outcome.vision_source == "surrogate" ? "; vision from the SURROGATE CNN" : "");
  fmt::print("study: {}\n       {}\n       {}\n       {}\n", outcome.markdown.string(), outcome.study_csv.string(),
             outcome.gains_csv.string(), outcome.claims_csv.string());
}

void run(const StudyCommandOptions& options) {
  const ScopedThreadCount threads(threads_asked(options.threads));
  PlannerSession planners(options.planners);
  for (const std::filesystem::path& scenario : study_base_scenarios(options.family)) {
    load_scenario_python(scenario, planners);
  }
  if (quiet_rank()) {
    serve(options, planners.registry());
    return;
  }
  const std::unique_ptr<SweepRunner> across_ranks = job_sweep_runner();
  if (across_ranks && !options.quiet) {
    fmt::print(stderr, "study: every sweep across {} MPI ranks\n", mpi_job()->size());
  }
  StudyFileOptions run;
  run.directory = options.output;
  run.files = options.files;
  run.restart = options.restart;
  if (options.runs > 0) {
    run.runs = options.runs;
  }
  if (options.count > 0) {
    run.count = options.count;
  }
  run.scenario_keys = stopping_keys(options.precision, options.max_runs, options.comparisons);
  run.stop_requested = &stop_requested;
  run.runner = across_ranks.get();
  if (!options.quiet) {
    run.starting = [](const std::string& set, const StudyMember& member, std::size_t position, std::size_t members) {
      if (set.empty()) {
        fmt::print(stderr, "study: {}/{} scenario {} ({}): {}\n", position + 1, members, member.number, member.variant,
                   member.summary);
      } else {
        fmt::print(stderr, "leaderboard: {} {}/{}: {}\n", set, position + 1, members, member.summary);
      }
    };
    run.solving = [](const std::string& set, std::size_t members) {
      fmt::print(stderr, "leaderboard: {}: solving the planning limit of its {} scenarios (or reusing it)\n", set,
                 members);
    };
  }
  const StudyFileOutcome outcome = [&] {
    const StopOnSignals stop_on_signals;
    return run_study_file(options.family, planners.registry(), run);
  }();
  if (outcome.interrupted()) {
    stopped(outcome.kept());
  }
  if (const auto* leaderboard = std::get_if<LeaderboardRun>(&outcome.run)) {
    print_leaderboard(leaderboard->spec, leaderboard->outcome);
  } else {
    print_study(std::get<FamilyRun>(outcome.run).outcome);
  }
}

} // namespace

void add_study_command(CLI::App& app) {
  auto options = std::make_shared<StudyCommandOptions>();
  auto* command = app.add_subcommand("study", "Sweep every scenario (and variant) of a scenario family and write "
                                              "study.csv, study_gains.csv, study_claims.csv and study.md; or run a "
                                              "leaderboard file (one with [[sets]]): leaderboard.csv and .md");
  command->add_option("family", options->family, "family or leaderboard TOML file (scenarios/README.md)")->required();
  command->add_option("--out", options->output, "output directory (default: results/<family name>)");
  command->add_option("--dataset", options->files.dataset, "dataset file (default: dataset.h5 in the cache)");
  command->add_option("--language-cache", options->files.language_cache,
                      "language cache (default: results/perception/language_cache.h5)");
  command->add_option("--vision-cache", options->files.vision_cache,
                      "vision cache (default: results/perception/vision_cache.h5)");
  command->add_option("--tempering", options->files.tempering,
                      "exponents of tempered fusion for VLt-k (default: results/perception/fusion_tempering.h5)");
  add_planner_source_options(*command, options->planners);
  add_threads_option(*command, options->threads);
  command->add_option("--runs", options->runs, "leaderboards: runs per scenario, replacing the file's (a short version)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000'000}));
  command->add_option("--count", options->count, "leaderboards: at most this many scenarios of each family")
      ->check(CLI::Range(std::uint32_t{1}, kMaxFamilyScenarios));
  command->add_option("--precision", options->precision,
                      "give every scenario a precision target: each cell stops once its anytime-valid 95 % interval "
                      "is within this of its rate (docs/semantics.md §6.4)");
  command->add_option("--max-runs", options->max_runs, "cap the precision target's runs per cell")
      ->check(CLI::PositiveNumber);
  command->add_option("--compare", options->comparisons,
                      "give every scenario this sequential comparison, A=B or \"baseline\" (repeatable; "
                      "docs/semantics.md §6.5)")
      ->allow_extra_args(false);
  command->add_flag("--restart", options->restart, "discard the sweeps of an earlier run of this study first");
  command->add_flag("--quiet", options->quiet, "no progress lines");
  command->callback([options] { run(*options); });
}

} // namespace hazsim::cli
