// `hazsim sweep SCENARIO`: every (planner, modality, τ) cell of a scenario, in parallel.

#include "commands.hpp"
#include "experiment_options.hpp"

#include "hazsim/file_io.hpp"
#include "hazsim/paths.hpp"
#include "hazsim/resource_usage.hpp"
#include "hazsim/results_file.hpp"
#include "hazsim/sweep.hpp"
#include "hazsim/sweep_summary.hpp"

#include <fmt/format.h>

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

void run(const SweepCommandOptions& options) {
  const auto session = open_session(options.experiment, options.runs);
  const Experiment& experiment = session->experiment();
  const std::filesystem::path directory =
      options.output.empty() ? paths::results_directory() / experiment.scenario().name : std::filesystem::path(options.output);
  ResultsWriter writer(directory / "results.h5", experiment);
  SweepOptions sweep;
  sweep.block_runs = options.block_runs;
  sweep.sink = &writer;
  sweep.progress = progress_printer(options.quiet);
  const SweepOutcome outcome = run_sweep(experiment, session->registry, sweep);
  const std::vector<CellSummary> cells = summarise_cells(experiment, outcome);
  writer.finish(cells);
  write_file_atomically(directory / "summary.csv", summary_csv(experiment, cells));
  write_file_atomically(directory / "summary.md", summary_markdown(experiment, cells));

  fmt::print("{}", summary_text(experiment, cells));
  fmt::print("results: {}\nsummary: {}\n         {}\n", (directory / "results.h5").string(),
             (directory / "summary.csv").string(), (directory / "summary.md").string());
  const double seconds = std::max(outcome.seconds, 1e-9);
  fmt::print("simulated {} missions ({} cells × {} runs) in {:.3f} s on {} threads: {:.0f} missions/s, "
             "{:.2f} µs per replan (whole mission time / planner calls), peak memory {:.1f} MiB\n",
             outcome.missions, cells.size(), experiment.scenario().runs, outcome.seconds, outcome.threads,
             static_cast<double>(outcome.missions) / seconds,
             outcome.replans ? 1e6 * seconds * outcome.threads / static_cast<double>(outcome.replans) : 0.0,
             static_cast<double>(peak_memory_bytes()) / (1024.0 * 1024.0));
}

} // namespace

void add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepCommandOptions>();
  auto* command = app.add_subcommand("sweep", "Run every (planner, modality, τ) cell of a scenario; write "
                                              "results.h5, summary.csv and summary.md");
  add_experiment_options(*command, options->experiment);
  command->add_option("--out", options->output, "output directory (default: results/<scenario name>)");
  command->add_option("--runs", options->runs, "override the scenario's number of runs")->check(CLI::PositiveNumber);
  command->add_option("--block-runs", options->block_runs, "runs per block written (default: about 1/20 of the runs)")
      ->check(CLI::PositiveNumber);
  command->add_flag("--quiet", options->quiet, "no progress display");
  command->callback([options] { run(*options); });
}

} // namespace hazsim::cli
