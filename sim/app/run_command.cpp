// `hazsim run SCENARIO --planner P --modality M --tau T --run R`: replays one mission of a sweep.
// `--json FILE` writes its JSON trace; `--json` alone (or `--json -`) prints only that document on
// stdout, for a pipe, and the summary goes to stderr.

#include "commands.hpp"
#include "experiment_options.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/engine/mission.hpp"
#include "hazsim/results/mission_trace_json.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>

namespace hazsim::cli {
namespace {

struct RunOptions {
  ExperimentOptions experiment;
  std::string planner;
  std::string modality;
  int tau = 0;
  std::uint64_t run = 0;
  bool trace = false;
  bool json_given = false; //!< --json was given, with or without a file
  std::string json;        //!< its file; "-" for stdout (the value of --json alone)
};

void run(const RunOptions& options) {
  const auto session = open_session(options.experiment);
  const Experiment& experiment = session->experiment();
  if (options.run >= experiment.scenario().runs) {
    throw UsageError(fmt::format("--run {} is outside the scenario's runs 0..{}", options.run,
                                 experiment.scenario().runs - 1));
  }
  const std::size_t cell = experiment.require_cell(options.planner, options.modality, options.tau);
  if (options.json_given && options.json.empty()) {
    throw UsageError("--json: the file name is empty (give a FILE, or '-' or nothing for stdout)");
  }
  const bool json_to_stdout = options.json_given && options.json == "-";
  std::vector<TraceEntry> trace;
  const bool want_trace = options.trace || options.json_given;
  std::vector<double> metrics;
  const MissionRecord record =
      replay_mission(experiment, session->registry(), cell, options.run, want_trace ? &trace : nullptr, &metrics);
  const std::string json = options.json_given ? mission_trace_json(experiment, cell, options.run, record, trace) : "";
  // With the JSON on stdout, stdout carries nothing else: the document replaces the text trace and
  // the summary moves to stderr.
  std::FILE* out = json_to_stdout ? stderr : stdout;
  if (options.trace && !json_to_stdout) {
    fmt::print("{}", format_trace(experiment, trace));
  }
  const Scenario& scenario = experiment.scenario();
  fmt::print(out, "{} run {}: {} at vertex {} after {} steps, {:.3f} {}, {:.2f} {} ({} replans)\n",
             experiment.cell_name(cell), options.run, mission_end_name(record.end),
             experiment.graph().vertex(record.final_vertex).id, record.steps, record.time, time_unit(scenario),
             record.path_length, length_unit(scenario), record.replans);
  const std::vector<MetricSpec>& declared = scenario.planners[experiment.cells()[cell].planner].metrics;
  for (std::size_t k = 0; k < metrics.size(); ++k) { // the planner's own per-run metrics, if it has any
    fmt::print(out, "{}{} = {}{}", k == 0 ? "metrics: " : ", ", declared[k].name, metrics[k], k + 1 == metrics.size() ? "\n" : "");
  }
  if (const std::string note = vision_source_note(experiment); !note.empty() && experiment.cells()[cell].modality.uses_vision()) {
    fmt::print(out, "{}\n", note);
  }
  if (json_to_stdout) {
    fmt::print("{}", json);
  } else if (options.json_given) {
    write_file_atomically(options.json, json);
    fmt::print("trace: {}\n", options.json);
  }
}

} // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  auto* command = app.add_subcommand("run", "Replay one mission of a scenario's sweep (the same simulation), "
                                            "optionally with its event trace");
  add_experiment_options(*command, options->experiment);
  command->add_option("--planner", options->planner, "planner label")->required();
  command->add_option("--modality", options->modality, "modality, e.g. VL-10")->required();
  command->add_option("--tau", options->tau, "tolerated danger τ")->required()->check(CLI::Range(1, 5));
  command->add_option("--run", options->run, "run index (0-based)")->required();
  command->add_flag("--trace", options->trace, "print the mission's event trace");
  // expected(0, 1): `--json` may stand alone; CLI11 then gives it the default string, "-".
  CLI::Option* json = command
                          ->add_option("--json", options->json,
                                       "write the map, the run's world, the path, the events and every decision's "
                                       "beliefs as JSON to FILE; alone or with '-', print only the JSON on stdout")
                          ->expected(0, 1)
                          ->default_str("-")
                          ->type_name("[FILE]");
  command->callback([options, json] {
    options->json_given = json->count() > 0;
    run(*options);
  });
}

} // namespace hazsim::cli
