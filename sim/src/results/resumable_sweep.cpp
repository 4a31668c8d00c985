#include "hazsim/results/resumable_sweep.hpp"

#include "hazsim/results/comparison_summary.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/fault_injection.hpp"
#include "hazsim/engine/block_totals.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/results/result_guard.hpp"
#include "hazsim/results/results_file.hpp"
#include "hazsim/results/sweep_journal.hpp"
#include "hazsim/results/write_behind_sink.hpp"

#include <fmt/format.h>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

SweepJournal resume_journal(const ResumableSweepOptions& options, const Experiment& experiment) {
  const fs::path& directory = options.directory;
  if (!SweepJournal::exists(directory)) {
    const bool complete = fs::exists(directory / "results.h5");
    throw UsageError(fmt::format("nothing to resume in {}: it holds no interrupted sweep{}", directory.string(),
                                 complete ? " (its results.h5 is from a finished one)" : ""));
  }
  const JournalHeader found = SweepJournal::read_header(directory);
  const std::uint64_t block_runs =
      options.block_runs > 0 ? sweep_block_runs(experiment.scenario().runs, options.block_runs) : found.block_runs;
  if (const std::optional<std::string> refusal = resume_refusal(found, journal_header(experiment, block_runs))) {
    throw UsageError(fmt::format("cannot resume the sweep in {}: {}", directory.string(), *refusal));
  }
  return SweepJournal::open(directory, experiment);
}

// The journal to write to: a new one, or (with resume) the interrupted sweep's, once checked.
SweepJournal open_journal(const ResumableSweepOptions& options, const Experiment& experiment) {
  const fs::path& directory = options.directory;
  // A journal that a sweep is writing now is not interrupted: neither resumable nor discardable.
  if (SweepJournal::in_use(directory)) {
    throw UsageError(fmt::format("{}: another hazsim sweep is writing to this directory now; wait for it, or give "
                                 "another --out",
                                 directory.string()));
  }
  if (options.policy == JournalPolicy::resume) {
    return resume_journal(options, experiment);
  }
  if (SweepJournal::exists(directory)) {
    if (options.policy != JournalPolicy::restart) {
      const JournalHeader found = SweepJournal::read_header(directory);
      throw UsageError(fmt::format("{} holds an interrupted sweep of '{}' ({} runs): continue it with --resume, or "
                                   "discard it with --restart",
                                   directory.string(), found.scenario_name, found.runs));
    }
    fs::remove_all(SweepJournal::directory_of(directory));
  }
  const std::uint64_t block_runs = sweep_block_runs(experiment.scenario().runs, options.block_runs);
  return SweepJournal::create(directory, journal_header(experiment, block_runs), experiment);
}

// Why the results in `directory` cannot stand for a sweep of `experiment` (a clause completing
// "not reusing <directory>: …"), or nothing when they can; then `totals` holds them.
std::optional<std::string> reuse_refusal(const Experiment& experiment, const fs::path& directory,
                                         std::vector<CellTotals>& totals) {
  const fs::path file = directory / "results.h5";
  if (!fs::exists(file)) {
    return "it holds no results.h5";
  }
  if (SweepJournal::exists(directory)) {
    return SweepJournal::in_use(directory) ? "a sweep is running in it" : "it holds an interrupted sweep";
  }
  FinishedResults found;
  try {
    found = read_finished_results(file);
  } catch (const InputError& error) {
    return fmt::format("its results.h5 cannot be read ({})", error.what());
  }
  const Scenario& scenario = experiment.scenario();
  if (found.runs != scenario.runs) {
    return fmt::format("its results.h5 has {} runs per cell, not {}", found.runs, scenario.runs);
  }
  if (found.records != records_mode_name(scenario.records)) {
    return fmt::format("its results.h5 has records '{}', not '{}'", found.records, records_mode_name(scenario.records));
  }
  if (found.inputs_key != sweep_inputs_key(experiment)) {
    return "its results.h5 was made from other inputs (scenario, map, dataset, perception caches or hazsim version)";
  }
  // Equal keys imply equal cells; checking them keeps a hand-edited file from being summarised.
  const auto& cells = experiment.cells();
  bool same_cells = found.planner.size() == cells.size();
  for (std::size_t c = 0; same_cells && c < cells.size(); ++c) {
    same_cells = found.planner[c] == scenario.planners[cells[c].planner].label &&
                 found.modality[c] == cells[c].modality.name() && found.tau[c] == cells[c].tau &&
                 found.totals[c].runs == scenario.runs;
  }
  if (!same_cells) {
    return "its results.h5 holds other cells, or cells with other run counts";
  }
  totals = std::move(found.totals);
  return std::nullopt;
}

enum class SummaryFiles { keep_existing, rewrite };

// summary.csv, summary.md and, with comparisons, comparisons.csv from the cells, beside them;
// keep_existing leaves a file that is there as it is.
void write_summaries(const Experiment& experiment, ResumableSweepOutcome& outcome, SummaryFiles mode) {
  const auto write = [mode](const fs::path& file, const auto& text) {
    if (mode == SummaryFiles::rewrite || !fs::exists(file)) {
      write_file_atomically(file, text());
    }
  };
  write(outcome.summary_csv, [&] { return summary_csv(experiment, outcome.cells); });
  write(outcome.summary_md, [&] { return summary_markdown(experiment, outcome.cells); });
  if (!experiment.comparisons().empty()) {
    outcome.comparisons_csv = outcome.summary_csv.parent_path() / "comparisons.csv";
    write(outcome.comparisons_csv,
          [&] { return comparisons_csv(experiment, summarise_comparisons(experiment, outcome.cells)); });
  }
}

// The finished sweep in the directory as the outcome of this one, with its summaries in place.
ResumableSweepOutcome reused_outcome(const Experiment& experiment, const ResumableSweepOptions& options,
                                     std::vector<CellTotals> totals) {
  ResumableSweepOutcome outcome;
  outcome.reused = true;
  outcome.journal = SweepJournal::directory_of(options.directory);
  SweepOutcome& sweep = outcome.sweep;
  sweep.totals = std::move(totals);
  sweep.runs_done = experiment.scenario().runs;
  count_missions_and_replans(sweep);
  outcome.cells = summarise_cells(experiment, sweep);
  outcome.results = options.directory / "results.h5";
  outcome.summary_csv = options.directory / "summary.csv";
  outcome.summary_md = options.directory / "summary.md";
  require_finite_cells(experiment, outcome.cells, outcome.summary_csv.string());
  write_summaries(experiment, outcome, SummaryFiles::keep_existing); // they were written from these very cells
  return outcome;
}

// results.h5 from the journal's blocks (one in memory at a time), then the summaries.
void write_results(const Experiment& experiment, const SweepJournal& journal, ResumableSweepOutcome& outcome) {
  require_finite_cells(experiment, outcome.cells, outcome.summary_csv.string());
  ResultsWriter writer(outcome.results, experiment);
  journal.replay_records([&writer](const RunBlock& block) { writer.write_block(block); });
  writer.finish(outcome.cells);
  write_summaries(experiment, outcome, SummaryFiles::rewrite);
}

} // namespace

ResumableSweepOutcome run_resumable_sweep(const Experiment& experiment, const PlannerRegistry& registry,
                                          const ResumableSweepOptions& options) {
  if (options.reuse) {
    std::vector<CellTotals> totals;
    const std::optional<std::string> refusal = reuse_refusal(experiment, options.directory, totals);
    if (!refusal) {
      return reused_outcome(experiment, options, std::move(totals));
    }
    if (options.not_reusing) {
      options.not_reusing(*refusal);
    }
  }
  const bool directory_was_there = fs::exists(options.directory);
  SweepJournal journal = open_journal(options, experiment);
  ResumableSweepOutcome outcome;
  outcome.journal = SweepJournal::directory_of(options.directory);
  outcome.resumed_at = journal.runs_done();
  if (outcome.resumed_at > 0 && options.resuming) {
    options.resuming(outcome.resumed_at);
  }
  SweepOptions sweep;
  sweep.block_runs = journal.header().block_runs;
  sweep.progress = options.progress;
  sweep.first_run = journal.runs_done();
  sweep.initial_totals = journal.totals();
  sweep.stop_requested = options.stop_requested;
  if (experiment.scenario().records == RecordsMode::all) {
    sweep.shard_directory = SweepJournal::directory_of(options.directory);
  }
  try {
    // The journal's fsyncs happen on a writer thread while the team simulates the next block;
    // leaving this scope (normally or by an exception) waits until every block is in the journal.
    WriteBehindSink behind(journal);
    sweep.sink = &behind;
    LocalSweepRunner local;
    SweepRunner& runner = options.runner ? *options.runner : local;
    outcome.sweep = runner.run(experiment, registry, sweep);
    behind.finish();
    if (outcome.sweep.ranks > 1) { // rank 0's journal is part of its coordination
      outcome.sweep.coordination_cpu_seconds += journal.write_cpu_seconds();
    }
  } catch (...) {
    // A failure before any block was saved leaves nothing worth resuming; after, the saved
    // blocks are kept (a full disk, say, can be freed and the sweep resumed).
    if (journal.runs_done() == 0) {
      journal.remove();
      std::error_code ignored; // the output directory too, if this sweep made it and left it empty
      if (!directory_was_there && fs::is_empty(options.directory, ignored)) {
        fs::remove(options.directory, ignored);
      }
    }
    throw;
  }
  if (outcome.sweep.interrupted) {
    return outcome;
  }
  outcome.cells = summarise_cells(experiment, outcome.sweep);
  outcome.results = options.directory / "results.h5";
  outcome.summary_csv = options.directory / "summary.csv";
  outcome.summary_md = options.directory / "summary.md";
  write_results(experiment, journal, outcome);
  reach_fault_point("results-committed", 0);
  journal.remove();
  return outcome;
}

} // namespace hazsim
