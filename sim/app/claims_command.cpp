// `hazsim claims NAME=PATH …`: the paper's planning claims checked on sweeps and studies, one
// column per NAME (study/reproduction_table.hpp); with --out, the table is also written to a file.
// --planner and --baseline check another planner's claims and take its gains over any cell.

#include "commands.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/study/reproduction_table.hpp"

#include <fmt/format.h>

#include <memory>

namespace hazsim::cli {
namespace {

struct ClaimsOptions {
  std::vector<std::string> columns;
  std::string output;
  std::string planner = "risk-aware";
  std::string baseline; //!< "" = each sweep's own
};

void run(const ClaimsOptions& options) {
  std::vector<ReproductionColumn> columns;
  for (const std::string& column : options.columns) {
    const std::size_t equals = column.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == column.size()) {
      throw UsageError(fmt::format("'{}': give each column as NAME=PATH (a results.h5, a sweep's or a study's "
                                   "directory)",
                                   column));
    }
    columns.push_back(reproduction_column(column.substr(0, equals), column.substr(equals + 1)));
  }
  ClaimsSubject subject{options.planner, std::nullopt};
  check_cells_exist(columns, subject.planner, "", "--planner");
  if (!options.baseline.empty()) {
    subject.reference = ClaimsSubject::parse_reference(options.baseline, "--baseline");
    check_cells_exist(columns, subject.reference->label, subject.reference->modality, "--baseline");
  }
  const std::string table = reproduction_table_markdown(columns, subject);
  if (!options.output.empty()) {
    write_file_atomically(options.output, "# Reproducing the paper\n\n" + table);
  }
  fmt::print("{}", table);
  if (!options.output.empty()) {
    fmt::print("written: {}\n", options.output);
  }
}

} // namespace

void add_claims_command(CLI::App& app) {
  auto options = std::make_shared<ClaimsOptions>();
  auto* command = app.add_subcommand("claims", "Check the paper's planning claims with paired tests on sweeps and "
                                               "studies: one column per NAME=PATH");
  command->add_option("columns", options->columns, "NAME=PATH, PATH a results.h5, a sweep's or a study's directory")
      ->required();
  command->add_option("--out", options->output, "also write the table as Markdown to this file");
  command->add_option("--planner", options->planner, "the planner label whose claims and gains are checked")
      ->capture_default_str();
  command->add_option("--baseline", options->baseline,
                      "take the gains over this cell, LABEL/MODALITY at each τ, paired run by run (default: each "
                      "sweep's own baseline)");
  command->callback([options] { run(*options); });
}

} // namespace hazsim::cli
