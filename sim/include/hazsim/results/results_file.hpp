#pragma once
//! \file results_file.hpp
//! `results.h5` (`hazsim-results`, version 2; layout in docs/data-formats.md): the resolved
//! scenario and the inputs' provenance as root attributes, the map, every run's record per cell
//! in datasets that grow along the run axis (unless the scenario's records mode is "none") with
//! the planners' per-run metrics beside them (metric_columns_io.hpp, which also reads one cell's
//! metric column back), and per-cell counts and statistics. No NaN or infinity is written
//! (result_guard.hpp).
//! The bytes of the file depend on its content only: the runs are written in pieces of one chunk
//! (a number of rows fixed by the scenario's runs and cells), whatever the size of the blocks they
//! arrive in, so the HDF5 library sees the same calls in the same order for any block size, thread
//! count or number of MPI ranks, and allocates the file the same way.
//! The file is written under a temporary name and renamed into place when the sweep is complete;
//! read_finished_results reads back what a later sweep needs to reuse it, and what its summary
//! tables are made from (cell_summaries).

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/scenario/experiment.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/engine/owned_run_block.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <filesystem>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

inline constexpr std::string_view kResultsFiletype = "hazsim-results";
//! Version 2: the caches read as CacheSources (perception/cache_sources.hpp: `vision_detail` for
//! version 1's `vision_source_detail`, a cache not read has an empty name instead of "none").
inline constexpr std::int64_t kResultsVersion = 2;

class ResultsWriter final : public SweepSink {
public:
  //! Starts the file: metadata, map and empty run datasets.
  ResultsWriter(const std::filesystem::path& destination, const Experiment& experiment);

  //! Appends a block of runs (with records "none": only checks them).
  void write_block(const RunBlock& block) override;
  //! Writes the per-cell results and puts the file in place.
  void finish(const std::vector<CellSummary>& cells);

private:
  void write_metadata() const;
  void write_map() const;
  //! Appends `rows` to the run datasets: one chunk's rows, or the last rows at the end.
  void append_runs(const RunBlock& rows) const;

  const Experiment& experiment_;
  AtomicFile output_;
  std::optional<h5::Node> file_;
  std::uint64_t runs_received_ = 0;
  std::uint64_t chunk_rows_ = 1;
  OwnedRunBlock waiting_; //!< rows received but fewer than a chunk's, not yet written
};

//! What a finished results.h5 records about the sweep that wrote it: enough to tell whether it
//! stands for another sweep, and that sweep's per-cell totals.
struct FinishedResults {
  std::string inputs_key;   //!< `@provenance_inputs_key`: sweep_inputs_key of its experiment
  std::uint64_t runs = 0;   //!< `@runs`: runs per cell
  std::string records;      //!< `@records`: "all" or "none"
  std::string vision_source; //!< `@vision_source`: "surrogate", "import" or "none"
  std::vector<std::string> planner, planner_name, modality; //!< `cells/planner`, `planner_name`, `modality`
  std::vector<std::int32_t> tau;              //!< `cells/tau`
  std::vector<std::int64_t> baseline;         //!< `cells/baseline`: the baseline cell with the same τ, −1 for none
  std::vector<CellTotals> totals;             //!< `cells/*` through read_cell_totals
};

//! Reads those fields of the results.h5 at `path`; InputError (naming the file and the object)
//! when it is not a readable `hazsim-results` file of this version.
FinishedResults read_finished_results(const std::filesystem::path& path);

//! The cells' summaries as the sweep that wrote the file made them (summarise_cell on the recorded
//! totals and baselines): the rows of its summary.csv.
std::vector<CellSummary> cell_summaries(const FinishedResults& results);

} // namespace hazsim
