// `hazsim solve SCENARIO --modality M --tau T [--max-states N] [--json]`: the exact maximal success
// probability of a mission under the scenario's own model (solve/mission_solver.hpp,
// docs/semantics.md §4, "The planning limit"), per start and the mean over the starts, with the information states
// and the time it took.

#include "commands.hpp"
#include "experiment_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/resource_usage.hpp"
#include "hazsim/solve/mission_solver.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <memory>

namespace hazsim::cli {
namespace {

struct SolveCommandOptions {
  ExperimentOptions experiment;
  std::string modality;
  int tau = 0;
  std::uint64_t max_states = SolveOptions{}.max_states;
  std::string model = "scenario";
  bool json = false;
};

void run_solve(const SolveCommandOptions& options) {
  const std::optional<Modality> modality = parse_modality(options.modality);
  if (!modality) {
    throw UsageError("--modality: " + unknown_modality_message(options.modality));
  }
  const auto session = open_session(options.experiment);
  const Experiment& experiment = session->experiment();
  // A scenario's modalities are checked against the data when it loads (each pool image's vision
  // estimate and words); one no planner uses was not, and its caches may not have been read.
  const auto& planners = experiment.scenario().planners;
  if (std::none_of(planners.begin(), planners.end(), [&](const PlannerSpec& planner) {
        return std::find(planner.modalities.begin(), planner.modalities.end(), *modality) != planner.modalities.end();
      })) {
    throw UsageError(fmt::format("--modality {}: no planner of the scenario senses with {}, so the data were not "
                                 "checked for it; give a planner that modality",
                                 modality->name(), modality->name()));
  }
  const auto started = std::chrono::steady_clock::now();
  SolveResult result;
  try {
    result = solve_mission(experiment, *modality, options.tau,
                           SolveOptions{options.max_states, *kSolvedModelWords.parse(options.model)});
  } catch (const SolverLimitError& error) {
    throw UsageError(fmt::format("{}: cannot solve {} at τ = {}: {}", experiment.scenario().file.string(),
                                 modality->name(), options.tau, error.what()));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const Graph& graph = experiment.graph();
  if (options.json) {
    nlohmann::ordered_json starts = nlohmann::ordered_json::array();
    for (const StartValue& start : result.starts) {
      starts.push_back({{"start", graph.vertex(start.start).id}, {"success", start.success}});
    }
    const nlohmann::ordered_json document{{"scenario", experiment.scenario().name},
                                          {"modality", modality->name()},
                                          {"tau", options.tau},
                                          {"model", options.model},
                                          {"success", result.success},
                                          {"starts", starts},
                                          {"states", result.states},
                                          {"seconds", seconds},
                                          {"peak_memory_bytes", peak_memory_bytes()}};
    fmt::print("{}\n", document.dump());
    return;
  }
  fmt::print("{} {} τ={}: optimal success {:.6f} in the {} model (mean over {} start{})\n",
             experiment.scenario().name, modality->name(), options.tau, result.success,
             options.model == "beliefs" ? "team's belief" : "scenario's", result.starts.size(),
             result.starts.size() == 1 ? "" : "s");
  for (const StartValue& start : result.starts) {
    fmt::print("  from {}: {:.6f}\n", graph.vertex(start.start).id, start.success);
  }
  fmt::print("{} {} in {:.3f} s, peak memory {:.1f} MiB; exact: dynamic programming over information states, "
             "no sampling\n",
             result.states, modality->kind == ModalityKind::oracle ? "image assignments" : "information states",
             seconds, static_cast<double>(peak_memory_bytes()) / (1024.0 * 1024.0));
}

} // namespace

void add_solve_command(CLI::App& app) {
  auto options = std::make_shared<SolveCommandOptions>();
  auto* command = app.add_subcommand("solve", "The exact optimal success of a mission under the scenario's own model "
                                              "(dynamic programming over information states): the planning limit");
  add_experiment_options(*command, options->experiment);
  command->add_option("--modality", options->modality, "a modality of the scenario's planners: no-sensor, vision, L-k, VL-k, VLt-k, full-knowledge or oracle")->required();
  command->add_option("--tau", options->tau, "tolerated danger τ")->required()->check(CLI::Range(1, 5));
  command->add_option("--model", options->model,
                      "scenario: the scenario's own model (each image from its pool); beliefs: the team's belief "
                      "model (each level from the prior, estimates from the fusion's likelihoods), the problem the "
                      "paper's heuristic approximates")
      ->check(CLI::IsMember({"scenario", "beliefs"}))
      ->capture_default_str();
  command->add_option("--max-states", options->max_states, "refuse beyond this many information states")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1'000'000'000}))
      ->capture_default_str();
  command->add_flag("--json", options->json,
                    "JSON (keys: success, the mean over starts; starts: [{start, success}]; states; seconds)");
  command->callback([options] { run_solve(*options); });
}

} // namespace hazsim::cli
