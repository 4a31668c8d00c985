#pragma once
//! \file results_file.hpp
//! `results.h5` (`hazsim-results`, version 1; layout in docs/data-formats.md): the resolved
//! scenario and the inputs' provenance as root attributes, the map, every run's record per cell
//! in datasets that grow block by block along the run axis (unless the scenario's records mode is
//! "none"), and per-cell counts and statistics. No NaN or infinity is written (result_guard.hpp).
//! The file is written under a temporary name and renamed into place when the sweep is complete.

#include "hazsim/io/atomic_file.hpp"
#include "hazsim/scenario/experiment.hpp"
#include "hazsim/io/h5.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/results/sweep_summary.hpp"

#include <filesystem>
#include <optional>

namespace hazsim {

inline constexpr std::string_view kResultsFiletype = "hazsim-results";
inline constexpr std::int64_t kResultsVersion = 1;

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

  const Experiment& experiment_;
  AtomicFile output_;
  std::optional<h5::Node> file_;
  std::uint64_t runs_written_ = 0;
};


} // namespace hazsim
