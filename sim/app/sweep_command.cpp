// `hazsim sweep SCENARIO`: every (planner, modality, τ) cell of a scenario, in parallel, through
// the library's crash-safe sweep (resumable_sweep.hpp): `--resume` continues an interrupted sweep,
// `--reuse` returns a finished one of the same inputs; here SIGINT and SIGTERM stop it after the
// current block, with the command that continues it.

#include "commands.hpp"
#include "experiment_options.hpp"
#include "mpi_ranks.hpp"
#include "continue_hint.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/core/resource_usage.hpp"
#include "hazsim/engine/cell_stopping.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/results/comparison_summary.hpp"
#include "hazsim/results/resumable_sweep.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <memory>
#include <unistd.h>

namespace hazsim::cli {
namespace {

struct SweepCommandOptions {
  ExperimentOptions experiment;
  std::string output;
  std::uint64_t runs = 0;
  std::uint64_t block_runs = 0;
  std::string records; //!< "" = the scenario's
  std::optional<std::string> baseline;
  std::optional<double> precision;
  std::optional<std::uint64_t> max_runs;
  std::vector<std::string> comparisons; //!< --compare, repeated; empty: the scenario's key `compare`
  bool resume = false;
  bool restart = false;
  bool reuse = false;
  bool quiet = false;
};

// A bar redrawn in place on a terminal; plain lines (one per block) in logs and pipes.
std::function<void(const SweepProgress&)> progress_printer(bool quiet) {
  if (quiet) {
    return {};
  }
  const bool terminal = isatty(fileno(stderr)) == 1;
  return [terminal](const SweepProgress& progress) {
    const double fraction = static_cast<double>(progress.runs_done) / static_cast<double>(progress.runs_total);
    if (terminal) {
      constexpr int width = 40;
      const int filled = static_cast<int>(fraction * width);
      fmt::print(stderr, "\rsweep [{}{}] {:5.1f}% {}/{} runs {:.1f} s", std::string(filled, '#'),
                 std::string(width - filled, '.'), 100 * fraction, progress.runs_done, progress.runs_total,
                 progress.seconds);
      if (progress.runs_done == progress.runs_total) {
        fmt::print(stderr, "\n");
      }
    } else {
      fmt::print(stderr, "sweep: {}/{} runs ({:.0f}%) {:.1f} s\n", progress.runs_done, progress.runs_total,
                 100 * fraction, progress.seconds);
    }
    std::fflush(stderr);
  };
}

void report_interruption(const ResumableSweepOutcome& outcome, const Experiment& experiment) {
  const int signal = stop_signal.load();
  if (isatty(fileno(stderr)) == 1) {
    fmt::print(stderr, "\n"); // end the progress bar's line
  }
  fmt::print(stderr, "hazsim: stopped by {} after {} of {} runs; the finished blocks are kept in {}\n",
             stop_signal_name(), outcome.sweep.runs_done, experiment.scenario().runs,
             outcome.journal.string());
  fmt::print(stderr, "hazsim: to continue: {}\n", this_command_line({"--resume", "--restart"}, "--resume"));
  throw CommandExit{128 + (signal == 0 ? SIGINT : signal)};
}

void print_report(const Experiment& experiment, const ResumableSweepOutcome& result) {
  const SweepOutcome& outcome = result.sweep;
  if (result.reused) {
    fmt::print("reused: {} is a finished sweep of the same inputs (inputs key {}); nothing simulated\n",
               result.results.string(), sweep_inputs_key(experiment).substr(0, 12));
  }
  fmt::print("{}", summary_text(experiment, result.cells));
  const std::vector<ComparisonSummary> comparisons = summarise_comparisons(experiment, result.cells);
  if (!comparisons.empty()) {
    fmt::print("{}", table_text(comparisons_table(comparisons, experiment.scenario().precision)));
  }
  if (cells_may_stop(experiment)) {
    const PrecisionSavings savings = precision_savings(experiment.scenario(), result.cells);
    const std::optional<double> target = experiment.scenario().precision;
    fmt::print("{}: {} missions, against {} for {} ({} runs per cell): {:.2f}×\n",
               target ? fmt::format("precision ±{}", *target) : std::string("sequential comparisons"),
               savings.missions, savings.fixed_missions,
               target ? "the fixed design of the same worst-case half-width" : "every cell running every run",
               savings.fixed_runs_per_cell,
               static_cast<double>(savings.missions) / static_cast<double>(std::max<std::uint64_t>(savings.fixed_missions, 1)));
  }
  fmt::print("results: {}\nsummary: {}\n         {}\n", result.results.string(), result.summary_csv.string(),
             result.summary_md.string());
  if (!result.comparisons_csv.empty()) {
    fmt::print("         {}\n", result.comparisons_csv.string());
  }
  if (result.reused) {
    return;
  }
  const double seconds = std::max(outcome.seconds, 1e-9);
  const std::uint64_t simulated = outcome.missions_simulated;
  const double rate = static_cast<double>(simulated) / seconds;
  // Whole missions per second on ordinary maps; slow sweeps (huge maps) keep two decimals.
  const std::string rate_text = rate >= 10 ? fmt::format("{:.0f}", rate) : fmt::format("{:.2f}", rate);
  const std::size_t cells = result.cells.size();
  const std::string workers = outcome.ranks > 1 ? fmt::format("{} MPI ranks ({} threads in all)", outcome.ranks,
                                                                outcome.threads)
                                                  : fmt::format("{} threads", outcome.threads);
  const std::optional<double> precision = experiment.scenario().precision;
  // With a precision target or comparisons the cells took different runs (summary.md says which).
  const std::string shape = precision ? fmt::format("{} cells to ±{}", cells, *precision)
                            : cells_may_stop(experiment)
                                ? fmt::format("{} cells, comparisons decided sequentially", cells)
                                : fmt::format("{} cells × {} runs", cells, simulated / std::max<std::size_t>(cells, 1));
  fmt::print("simulated {} missions ({}{}) in {:.3f} s on {}: {} missions/s, "
             "{:.2f} µs per replan (whole mission time / planner calls), peak memory {:.1f} MiB{}\n",
             simulated, shape,
             result.resumed_at > 0 ? fmt::format(", resumed at run {}", result.resumed_at) : std::string(),
             outcome.seconds, workers, rate_text,
             outcome.replans ? 1e6 * seconds * outcome.threads / static_cast<double>(outcome.replans) : 0.0,
             static_cast<double>(peak_memory_bytes()) / (1024.0 * 1024.0), outcome.ranks > 1 ? " (rank 0's)" : "");
  if (outcome.ranks > 1 && outcome.blocks > 0) {
    // What bounds a job's size (docs/mpi.md): rank 0's CPU per block, which no record passes through.
    fmt::print("rank 0 coordinated {} blocks with {:.1f} ms of CPU ({:.0f} µs per block: messages, totals, journal; "
               "polling not counted)\n",
               outcome.blocks, 1e3 * outcome.coordination_cpu_seconds,
               1e6 * outcome.coordination_cpu_seconds / static_cast<double>(outcome.blocks));
  }
}

// A rank other than 0 of an MPI job: it loads the experiment from the same command line while rank
// 0 does, and simulates what rank 0 sends until the job ends. A failure to load is rank 0's to
// report: it is the answer to the first block this rank is sent.
void serve(const SweepCommandOptions& options, const ScenarioOverrides& overrides) {
  const StopOnSignals stop_on_signals;
  std::unique_ptr<CommandSession> session;
  std::exception_ptr load_failure;
  try {
    session = open_session(options.experiment, overrides);
  } catch (...) {
    load_failure = std::current_exception();
  }
  serve_rank_zero([&](const std::filesystem::path&) {
    if (load_failure) {
      std::rethrow_exception(load_failure);
    }
    return ResolvedSweep{session->experiment(), session->registry()};
  });
}

void run(const SweepCommandOptions& options) {
  const ScenarioOverrides overrides{
      options.runs, options.records.empty() ? std::nullopt : std::optional(parse_records_mode(options.records)),
      options.precision, options.max_runs, options.baseline,
      options.comparisons.empty() ? std::nullopt : std::optional(options.comparisons)};
  if (quiet_rank()) {
    serve(options, overrides);
    return;
  }
  const std::unique_ptr<SweepRunner> across_ranks = job_sweep_runner();
  const auto session = open_session(options.experiment, overrides);
  const Experiment& experiment = session->experiment();
  ResumableSweepOptions sweep;
  sweep.directory = options.output.empty() ? paths::results_directory() / experiment.scenario().name
                                           : std::filesystem::path(options.output);
  sweep.policy = options.resume ? JournalPolicy::resume : options.restart ? JournalPolicy::restart : JournalPolicy::fresh;
  sweep.block_runs = options.block_runs;
  sweep.reuse = options.reuse;
  sweep.not_reusing = [&](const std::string& reason) {
    if (!options.quiet) {
      fmt::print(stderr, "sweep: not reusing {}: {}; running the sweep\n", sweep.directory.string(), reason);
    }
  };
  sweep.progress = progress_printer(options.quiet);
  sweep.resuming = [&](std::uint64_t runs_done) {
    if (!options.quiet) {
      fmt::print(stderr, "sweep: resuming at run {} of {}\n", runs_done, experiment.scenario().runs);
    }
  };
  sweep.stop_requested = &stop_requested;
  sweep.runner = across_ranks.get();
  if (across_ranks) {
    if (!options.quiet) {
      const std::uint64_t runs = experiment.scenario().runs;
      const std::uint64_t block_runs = sweep_block_runs(runs, options.block_runs);
      const std::uint64_t blocks = (runs + block_runs - 1) / block_runs;
      const auto ranks = static_cast<std::uint64_t>(mpi_job()->size());
      fmt::print(stderr, "sweep: across {} MPI ranks\n", ranks);
      if (!options.resume && blocks < 2 * ranks) {
        fmt::print(stderr, "sweep: only {} blocks of {} runs for {} ranks, so some ranks will wait: --block-runs {} "
                           "gives each rank about four\n",
                   blocks, block_runs, ranks, std::max<std::uint64_t>(1, runs / (4 * ranks)));
      }
    }
  }
  const ResumableSweepOutcome outcome = [&] {
    const StopOnSignals stop_on_signals;
    return run_resumable_sweep(experiment, session->registry(), sweep);
  }();
  if (outcome.interrupted()) {
    report_interruption(outcome, experiment);
  }
  if (stop_requested.load()) { // came after the last block had been simulated: said, not silent
    fmt::print(stderr, "hazsim: {} came after the last block was simulated; the sweep is complete\n",
               stop_signal_name());
  }
  print_report(experiment, outcome);
}

} // namespace

void add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepCommandOptions>();
  auto* command = app.add_subcommand("sweep", "Run every (planner, modality, τ) cell of a scenario; write "
                                              "results.h5, summary.csv and summary.md");
  add_experiment_options(*command, options->experiment);
  command->add_option("--out", options->output, "output directory (default: <results>/<scenario name>)");
  command->add_option("--runs", options->runs, "override the scenario's number of runs")->check(CLI::PositiveNumber);
  command->add_option("--precision", options->precision,
                      "stop each cell once its anytime-valid 95 % interval is within this of its rate on each side "
                      "(e.g. 0.02; docs/semantics.md §6.4)");
  command->add_option("--max-runs", options->max_runs, "cap a precision target's runs per cell")
      ->check(CLI::PositiveNumber);
  command->add_option("--baseline", options->baseline,
                      "compare every cell with this one instead of the scenario's key baseline: LABEL (its first "
                      "modality) or LABEL/MODALITY, \"\" for none");
  command->add_option("--compare", options->comparisons,
                      "decide this paired comparison sequentially, stopping its cells once the anytime-valid "
                      "interval of the difference excludes 0 (or is within --precision): A=B with A and B each "
                      "LABEL or LABEL/MODALITY, compared at every τ, or \"baseline\" for every cell against the "
                      "baseline; repeatable; replaces the scenario's key compare (docs/semantics.md §6.5)")
      ->allow_extra_args(false);
  command->add_option("--block-runs", options->block_runs, "runs per block written (default: about 1/20 of the runs)")
      ->check(CLI::PositiveNumber);
  command->add_option("--records", options->records,
                      "all: keep every run's record in results.h5; none: per-cell results only, O(block) memory "
                      "(default: the scenario's `records`, else all)")
      ->check(CLI::IsMember({"all", "none"}));
  auto* resume = command->add_flag("--resume", options->resume,
                                   "continue the interrupted sweep in the output directory (same scenario, inputs and "
                                   "hazsim; refused otherwise)");
  command->add_flag("--restart", options->restart, "discard an interrupted sweep in the output directory and start afresh")
      ->excludes(resume);
  command->add_flag("--reuse", options->reuse,
                    "reuse the results in the output directory when they were made from the same inputs "
                    "(scenario, --runs, --records, dataset, caches, hazsim version); otherwise run the sweep");
  command->add_flag("--quiet", options->quiet, "no progress display");
  command->callback([options] { run(*options); });
}

} // namespace hazsim::cli
