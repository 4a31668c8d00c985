// Sweeps and studies from Python: the library's crash-safe sweep (results/resumable_sweep.hpp) and
// study — the very calls `hazsim sweep` and `hazsim study` make — with the GIL released while they
// run, so that their OpenMP threads work in parallel (a Python planner takes the GIL for each of its
// calls). Ctrl-C stops them at the next block, with every finished block saved, as on the command line.

#include "planners.hpp"
#include "scenarios.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/stop_on_signals.hpp"
#include "hazsim/results/resumable_sweep.hpp"
#include "hazsim/session/study_file.hpp"
#include "hazsim/session/thread_count.hpp"

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <fmt/format.h>

#include <optional>

namespace hazsim::python {
namespace {

// Runs a long library call: the registry is frozen, the GIL released, and SIGINT/SIGTERM stop it
// between blocks (Python's own handler could not run until the call returned).
template <class Call> auto long_call(Call&& call) {
  const RegistryInUse registry_in_use;
  py::gil_scoped_release released;
  const StopOnSignals stop_on_signals;
  return call();
}

[[noreturn]] void raise_interrupted(const std::filesystem::path& kept, const std::string& continue_with) {
  PyErr_SetString(PyExc_KeyboardInterrupt,
                  fmt::format("stopped by {}; the finished blocks are kept in {}; {} continues",
                              stop_signal_name(), kept.string(), continue_with)
                      .c_str());
  throw py::error_already_set();
}

py::dict sweep(const std::shared_ptr<ScenarioHandle>& scenario, const std::filesystem::path& out,
               std::optional<int> threads, bool resume, bool restart, bool reuse, std::uint64_t block_runs,
               py::object progress) {
  if (resume && restart) {
    throw py::value_error("resume and restart exclude each other");
  }
  ResumableSweepOptions options;
  options.directory = out;
  options.policy = resume ? JournalPolicy::resume : restart ? JournalPolicy::restart : JournalPolicy::fresh;
  options.reuse = reuse;
  options.block_runs = block_runs;
  options.stop_requested = &stop_requested;
  if (!progress.is_none()) {
    options.progress = [progress](const SweepProgress& p) {
      py::gil_scoped_acquire gil;
      progress(p.runs_done, p.runs_total, p.seconds);
    };
  }
  const ScopedThreadCount thread_count(threads);
  const ResumableSweepOutcome outcome =
      long_call([&] { return run_resumable_sweep(scenario->experiment(), planner_registry(), options); });
  if (outcome.interrupted()) {
    raise_interrupted(outcome.journal, "hazsim.sweep(..., resume=True)");
  }
  return py::dict(py::arg("results") = outcome.results, py::arg("summary_csv") = outcome.summary_csv,
                  py::arg("summary_md") = outcome.summary_md, py::arg("comparisons_csv") = outcome.comparisons_csv,
                  py::arg("reused") = outcome.reused,
                  py::arg("resumed_at") = outcome.resumed_at, py::arg("seconds") = outcome.sweep.seconds,
                  py::arg("threads") = outcome.sweep.threads,
                  py::arg("missions_simulated") = outcome.sweep.missions_simulated);
}

py::dict study(const std::filesystem::path& file, const std::filesystem::path& out, std::optional<int> threads,
               bool restart, const py::dict& files, std::optional<std::uint64_t> runs,
               std::optional<std::uint32_t> count, std::optional<double> precision,
               std::optional<std::uint64_t> max_runs, const std::vector<std::string>& compare) {
  const ScopedThreadCount thread_count(threads);
  StudyFileOptions options;
  options.directory = out;
  options.files = experiment_files(files);
  options.restart = restart;
  options.runs = runs;
  options.count = count;
  options.scenario_keys = stopping_keys(precision, max_runs, compare);
  options.stop_requested = &stop_requested;
  const StudyFileOutcome outcome = long_call([&] { return run_study_file(file, planner_registry(), options); });
  if (outcome.interrupted()) {
    raise_interrupted(outcome.kept(), "hazsim.study(...) again");
  }
  if (const auto* leaderboard = std::get_if<LeaderboardRun>(&outcome.run)) {
    const LeaderboardOutcome& board = leaderboard->outcome;
    return py::dict(py::arg("kind") = "leaderboard", py::arg("csv") = board.csv, py::arg("markdown") = board.markdown,
                    py::arg("simulated") = board.simulated, py::arg("reused") = board.reused);
  }
  const StudyOutcome& study = std::get<FamilyRun>(outcome.run).outcome;
  std::vector<std::filesystem::path> sweeps;
  for (const StudyMember& member : study.members) {
    sweeps.push_back(member.directory);
  }
  return py::dict(py::arg("kind") = "study", py::arg("study_csv") = study.study_csv,
                  py::arg("gains_csv") = study.gains_csv, py::arg("claims_csv") = study.claims_csv,
                  py::arg("markdown") = study.markdown, py::arg("sweeps") = sweeps,
                  py::arg("simulated") = study.simulated, py::arg("reused") = study.reused);
}

} // namespace

void bind_sweeps(py::module_& module) {
  module.def("_sweep", &sweep, py::arg("scenario"), py::arg("out"), py::arg("threads"), py::arg("resume"),
             py::arg("restart"), py::arg("reuse"), py::arg("block_runs"), py::arg("progress"));
  module.def("_study", &study, py::arg("file"), py::arg("out"), py::arg("threads"), py::arg("restart"),
             py::arg("files"), py::arg("runs"), py::arg("count"), py::arg("precision"), py::arg("max_runs"),
             py::arg("compare"));
}

} // namespace hazsim::python
