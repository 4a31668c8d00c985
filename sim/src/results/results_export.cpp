#include "hazsim/results/results_export.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/atomic_file.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_h5.hpp"
#include "hazsim/results/export_sqlite.hpp"
#include "hazsim/results/results_file.hpp"

#include <fstream>
#include <memory>
#include <optional>

namespace hazsim {
namespace fs = std::filesystem;

namespace {

constexpr std::string_view kExportFiletype = "hazsim-export";
constexpr std::int64_t kExportVersion = 1;

// An export names its file exactly; a mistyped directory is refused, not created.
void require_directory(const fs::path& out) {
  const fs::path directory = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  std::error_code error;
  if (!fs::is_directory(directory, error)) {
    throw InputError(out.string(), "", "the directory " + directory.string() + " does not exist (create it first)");
  }
}

// Writes every table to its CSV file, then renames each into place.
void write_csv_files(const std::vector<std::pair<fs::path, const ExportTable*>>& files) {
  std::vector<std::unique_ptr<AtomicFile>> outputs;
  for (const auto& [path, table] : files) {
    outputs.push_back(std::make_unique<AtomicFile>(path));
    std::ofstream stream(outputs.back()->temporary_path(), std::ios::binary);
    write_table_csv(stream, *table);
    stream.close();
    if (!stream) {
      throw InputError(path.string(), "", "cannot write the file");
    }
  }
  for (const auto& output : outputs) {
    output->commit();
  }
}

} // namespace

fs::path summary_csv_path(const fs::path& out) {
  fs::path summary = out;
  summary.replace_filename(out.stem().string() + "-summary" + out.extension().string());
  return summary;
}

ExportOutcome export_results(const ExportRequest& request) {
  require_directory(request.out);
  const FinishedResults finished = read_finished_results(request.results);
  if (finished.records != "all" && !request.summary_only) {
    throw InputError(request.results.string(), "records",
                     "the file has no per-run records (records \"none\"): only its summary can be exported "
                     "(--summary-only)");
  }
  const std::vector<CellSummary> cells = cell_summaries(finished);
  const ExportTable summary = summary_table(cells, finished.vision_source);
  std::optional<RunRecordsTable> records;
  std::optional<ExportTable> records_table;
  if (!request.summary_only) {
    records = read_run_records(request.results);
    records_table = records_export_table(*records);
  }
  ExportOutcome outcome;
  outcome.summary_rows = summary.rows;
  outcome.record_rows = records_table ? records_table->rows : 0;
  if (request.format == ExportFormat::h5) {
    AtomicFile output(request.out);
    {
      const h5::Node file = h5::Node::create_file(output.temporary_path());
      h5::stamp_layout(file, kExportFiletype, kExportVersion);
      if (records_table) {
        write_table_h5(file, *records_table);
      }
      write_table_h5(file, summary);
    }
    output.commit();
    outcome.files.push_back(request.out);
    return outcome;
  }
  if (request.format == ExportFormat::sqlite) {
    std::vector<const ExportTable*> tables;
    if (records_table) {
      tables.push_back(&*records_table);
    }
    tables.push_back(&summary);
    write_export_sqlite(request.out, tables);
    outcome.files.push_back(request.out);
    return outcome;
  }
  std::vector<std::pair<fs::path, const ExportTable*>> files;
  if (records_table) {
    files.emplace_back(request.out, &*records_table);
    files.emplace_back(summary_csv_path(request.out), &summary);
  } else {
    files.emplace_back(request.out, &summary);
  }
  write_csv_files(files);
  for (const auto& file : files) {
    outcome.files.push_back(file.first);
  }
  return outcome;
}

} // namespace hazsim
