// `hazsim hazard SCENARIO --run R [--runs A:B] [--json] [--until SECONDS]`: the evolving hazard of
// runs of a scenario — its drawn parameters (linear-spread: growth, spread and every step's z;
// ignition-spread: ignition times and every link's delays) and each vertex's level changes — so
// that the model can be checked from the output alone (docs/semantics.md §3.7).

#include "commands.hpp"
#include "experiment_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/engine/hazard_run.hpp"

#include <fmt/format.h>

#include <charconv>
#include <limits>
#include <memory>

namespace hazsim::cli {
namespace {

struct HazardOptions {
  ExperimentOptions experiment;
  std::uint64_t run = 0;
  std::string runs; //!< "A:B": runs A … B − 1, one JSON document a line
  bool json = false;
  double until = std::numeric_limits<double>::infinity();
  std::uint64_t max_steps = 1000;
};

std::pair<std::uint64_t, std::uint64_t> parse_runs(const std::string& text, std::uint64_t scenario_runs) {
  const std::size_t colon = text.find(':');
  std::uint64_t first = 0, last = 0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  const bool read = colon != std::string::npos && std::from_chars(begin, begin + colon, first).ptr == begin + colon &&
                    std::from_chars(begin + colon + 1, end, last).ptr == end;
  if (!read || first >= last || last > scenario_runs) {
    throw UsageError(fmt::format("--runs '{}': expected A:B with 0 ≤ A < B ≤ {} (the scenario's runs)", text,
                                 scenario_runs));
  }
  return {first, last};
}

void run_hazard(const HazardOptions& options) {
  PlannerSession planners(options.experiment.planners);
  Scenario scenario = read_command_scenario(options.experiment.scenario, planners);
  const HazardSpec hazard = scenario.hazard;
  if (hazard.is_static()) {
    fmt::print("hazard: static — the danger of every vertex stays as it is drawn for the whole mission\n");
    return;
  }
  scenario.hazard = HazardSpec{}; // the world at the start is the static scenario's
  const auto loaded = load_experiment(std::move(scenario), options.experiment.files);
  const Experiment& experiment = *loaded->experiment;
  std::uint64_t first = options.run, last = options.run + 1;
  if (!options.runs.empty()) {
    std::tie(first, last) = parse_runs(options.runs, experiment.scenario().runs);
  } else if (options.run >= experiment.scenario().runs) {
    throw UsageError(fmt::format("--run {}: the scenario has runs 0 … {}", options.run, experiment.scenario().runs - 1));
  }
  for (std::uint64_t run = first; run < last; ++run) {
    const HazardRun result = simulate_hazard_run(experiment, hazard, run, options.until, options.max_steps);
    fmt::print("{}\n", options.json ? hazard_run_json(experiment, hazard, result)
                                    : hazard_run_text(experiment, hazard, result));
  }
}

} // namespace

void add_hazard_command(CLI::App& app) {
  auto options = std::make_shared<HazardOptions>();
  auto* command = app.add_subcommand("hazard", "Print the evolving hazard of a scenario's runs: the drawn parameters "
                                               "(linear-spread: every step's z; ignition-spread: ignition times, "
                                               "delays) and each vertex's level changes");
  add_experiment_options(*command, options->experiment);
  command->add_option("--run", options->run, "the run (0-based)")->capture_default_str();
  command->add_option("--runs", options->runs, "A:B: runs A … B − 1, one document a line")->excludes("--run");
  command->add_flag("--json", options->json, "JSON (keys: model, run, vertices, links; linear-spread also step, steps)");
  command->add_option("--until", options->until, "seconds of hazard to compute (default: linear-spread until every "
                                                 "level is 5 for good, ignition-spread every change)")
      ->check(CLI::PositiveNumber);
  command->add_option("--max-steps", options->max_steps, "linear-spread: at most this many hazard steps")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000}))
      ->capture_default_str();
  command->callback([options] { run_hazard(*options); });
}

} // namespace hazsim::cli
