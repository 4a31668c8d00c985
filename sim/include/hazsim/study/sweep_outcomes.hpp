#pragma once
//! \file sweep_outcomes.hpp
//! A finished sweep as the study and the claims read it back from its `results.h5`: every cell's
//! success rate and paired comparison with the baseline, and every run's success in every cell,
//! so that any two cells of the same τ can be compared run by run (the worlds are paired). A cell's
//! per-run planner metrics, run by run: read_metric_column (results/metric_columns_io.hpp).

#include "hazsim/core/stats.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! One cell of a finished sweep.
struct SweepCellOutcome {
  std::string planner;  //!< label
  std::string modality;
  int tau = 0;
  std::uint64_t runs = 0;
  std::uint64_t successes = 0;
  double rate = 0;
  Interval interval;                   //!< 95 % Wilson
  std::optional<std::size_t> baseline; //!< the baseline cell with the same τ
  double baseline_rate = 0;            //!< its rate (0 without one)
  PairedComparison gain;               //!< rate − baseline rate, paired 95 % interval, exact McNemar p
};

struct SweepOutcomes {
  std::filesystem::path file;
  std::string scenario;
  std::string description;
  std::string vision_source; //!< "surrogate", "import" or "none"
  std::uint64_t runs = 0;
  std::vector<SweepCellOutcome> cells;
  //! [cell][run]: 1 when the mission got out, over the runs the cell simulated (all of them, unless
  //! a precision target or a comparison stopped it: then a prefix of the sweep's runs).
  std::vector<std::vector<std::uint8_t>> success;

  //! The cell of planner label, modality and τ, if any.
  std::optional<std::size_t> find(std::string_view planner, std::string_view modality, int tau) const;
  //! Cell a against cell b over the runs both simulated: their paired difference and exact McNemar p.
  PairedComparison compare(std::size_t a, std::size_t b) const;
  //! The τ values, in the sweep's order.
  std::vector<int> taus() const;
};

//! Reads a `hazsim-results` file written with records "all" (the runs are needed for the paired
//! comparisons); InputError naming the file otherwise.
SweepOutcomes read_sweep_outcomes(const std::filesystem::path& results);

} // namespace hazsim
