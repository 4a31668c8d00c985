// `hazsim export RESULTS.h5 --format csv|sqlite|h5 --out FILE`: a finished sweep's records and summary
// as tables for other tools (results/results_export.hpp).

#include "commands.hpp"

#include "hazsim/results/results_export.hpp"

#include <fmt/format.h>

#include <memory>

namespace hazsim::cli {
namespace {

struct ExportOptions {
  std::string results;
  std::string format;
  std::string out;
  bool summary_only = false;
};

void run(const ExportOptions& options) {
  const ExportFormat format = options.format == "sqlite" ? ExportFormat::sqlite
                              : options.format == "h5"   ? ExportFormat::h5
                                                         : ExportFormat::csv;
  const ExportRequest request{options.results, format, options.out, options.summary_only};
  const ExportOutcome outcome = export_results(request);
  if (outcome.record_rows > 0) {
    fmt::print("records: {} rows (cells × runs)\n", outcome.record_rows);
  }
  fmt::print("summary: {} rows (cells)\n", outcome.summary_rows);
  for (const auto& file : outcome.files) {
    fmt::print("written: {}\n", file.string());
  }
}

} // namespace

void add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  auto* command = app.add_subcommand(
      "export", "Export a finished sweep's results.h5 as tables: `records` (one row per cell and run) and "
                "`summary` (summary.csv's rows)");
  command->footer("CSV: --out FILE holds the records, FILE's stem + \"-summary\" beside it the summary (records.csv, "
                  "records-summary.csv). SQLite: one database with the tables records and summary. HDF5: one file with the groups "
                  "records and summary, a dataset per column. With "
                  "--summary-only, FILE holds the summary alone (the one export of a sweep with records \"none\"). "
                  "Columns and paired comparisons: docs/data-formats.md, \"Exported tables\".");
  command->add_option("results", options->results, "a results.h5 written by `hazsim sweep`")->required();
  command->add_option("--format", options->format, "csv, sqlite or h5")
      ->required()
      ->check(CLI::IsMember({"csv", "sqlite", "h5"}));
  command->add_option("--out", options->out, "the file to write (its directory must exist)")->required();
  command->add_flag("--summary-only", options->summary_only, "export the per-cell summary alone");
  command->callback([options] { run(*options); });
}

} // namespace hazsim::cli
