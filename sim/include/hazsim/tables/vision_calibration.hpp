#pragma once
//! \file vision_calibration.hpp
//! `vision_calibration.csv` (docs/data-formats.md): the surrogate CNN (vision/vision_surrogate.hpp)
//! calibrated to rows of the paper's Table I, on the test images or on train+val, with its expected
//! metrics over its own noise on the test images and the metrics of one draw there — how close the
//! surrogate comes to each network the paper measured.

#include "hazsim/data/dataset.hpp"
#include "hazsim/io/table.hpp"
#include "hazsim/perception/metrics.hpp"
#include "hazsim/vision/vision_perception.hpp"
#include "hazsim/vision/vision_surrogate.hpp"

#include <cstdint>
#include <span>
#include <string>

namespace hazsim {

//! One line of `vision_calibration.csv`.
struct VisionCalibrationRow {
  std::string row;                     //!< the Table I row, e.g. "VGG-13"
  SurrogateCalibration calibrated_on = SurrogateCalibration::test;
  DangerMetrics expected_test;         //!< expected over the surrogate's noise, test images
  DangerMetrics realised_test;         //!< the draw of `seed`, test images
  SurrogateParameters parameters;
  PaperMetrics target;                 //!< the row as published
};

//! Fits the surrogate to Table I row `row` on the chosen images (with the test images' expected and
//! realised metrics); UsageError for an unknown row.
VisionCalibrationRow calibrate_surrogate(const Dataset& dataset, const std::string& row, SurrogateCalibration on,
                                         std::uint64_t seed);

//! The table, declared once (io/table.hpp): row, calibrated_on, top1_expected, rmse_expected,
//! off1_expected, top1_test, rmse_test, off1_test, paper_top1, paper_rmse, paper_off1, sigma,
//! lapse, temperature; top-1 and off-by-1 in percent (expected: over the noise on test; test: the
//! seed's draw; paper: the Table I row).
ExportTable vision_calibration_table(std::span<const VisionCalibrationRow> rows);

//! vision_calibration.csv: every column, every number exact.
std::string vision_calibration_csv(std::span<const VisionCalibrationRow> rows);

} // namespace hazsim
