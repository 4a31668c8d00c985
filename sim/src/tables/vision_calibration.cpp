#include "hazsim/tables/vision_calibration.hpp"

#include "hazsim/io/table_csv.hpp"
#include "hazsim/tables/paper_tables.hpp"
#include "hazsim/vision/vision_surrogate_fit.hpp"

#include <fmt/format.h>

#include <vector>

namespace hazsim {

VisionCalibrationRow calibrate_surrogate(const Dataset& dataset, const std::string& row, SurrogateCalibration on,
                                         std::uint64_t seed) {
  VisionCalibrationRow result;
  result.target = table_one_row(row);
  result.row = std::string(result.target.name);
  result.calibrated_on = on;
  const CalibrationImages images = calibration_images(dataset, on);
  result.parameters = fit_surrogate(images.view(), metric_target(result.target), seed).parameters;
  const CalibrationImages test = calibration_images(dataset, SurrogateCalibration::test);
  result.expected_test = expected_surrogate_metrics(test.votes, test.truth, result.parameters);
  std::vector<int> predicted;
  for (std::size_t k = 0; k < test.votes.size(); ++k) {
    predicted.push_back(surrogate_output(test.votes[k], result.parameters, seed, test.index[k]).level);
  }
  result.realised_test = danger_metrics(predicted, test.truth);
  return result;
}

ExportTable vision_calibration_table(std::span<const VisionCalibrationRow> rows) {
  const auto row_of = [rows](std::size_t r) -> const VisionCalibrationRow& { return rows[r]; };
  ExportTable table{"vision_calibration", rows.size(), {}, {"row", "calibrated_on"}};
  table.columns = {
      text_column("row", [row_of](std::size_t r) { return row_of(r).row; }),
      text_column("calibrated_on", [row_of](std::size_t r) { return std::string(calibration_name(row_of(r).calibrated_on)); }),
      real_column("top1_expected", [row_of](std::size_t r) { return 100 * row_of(r).expected_test.top1; })
          .titled("top-1 % expected")
          .shown(fixed(1)),
      real_column("rmse_expected", [row_of](std::size_t r) { return row_of(r).expected_test.rmse; })
          .titled("RMSE expected")
          .shown(fixed(2)),
      real_column("off1_expected", [row_of](std::size_t r) { return 100 * row_of(r).expected_test.off_by_one; })
          .titled("off-1 % expected")
          .shown(fixed(1)),
      real_column("top1_test", [row_of](std::size_t r) { return 100 * row_of(r).realised_test.top1; })
          .titled("top-1 % test")
          .shown(fixed(1)),
      real_column("rmse_test", [row_of](std::size_t r) { return row_of(r).realised_test.rmse; })
          .titled("RMSE test")
          .shown(fixed(2)),
      real_column("off1_test", [row_of](std::size_t r) { return 100 * row_of(r).realised_test.off_by_one; })
          .titled("off-1 % test")
          .shown(fixed(1)),
      real_column("paper_top1", [row_of](std::size_t r) { return row_of(r).target.top1_percent; })
          .titled("top-1 % paper")
          .shown(fixed(1)),
      real_column("paper_rmse", [row_of](std::size_t r) { return row_of(r).target.rmse; }).titled("RMSE paper").shown(fixed(2)),
      real_column("paper_off1", [row_of](std::size_t r) { return row_of(r).target.off_by_one_percent; })
          .titled("off-1 % paper")
          .shown(fixed(1)),
      real_column("sigma", [row_of](std::size_t r) { return row_of(r).parameters.noise_sd; }).for_machines_only(),
      real_column("lapse", [row_of](std::size_t r) { return row_of(r).parameters.lapse_rate; }).for_machines_only(),
      real_column("temperature", [row_of](std::size_t r) { return row_of(r).parameters.temperature; }).for_machines_only(),
  };
  return table;
}

std::string vision_calibration_csv(std::span<const VisionCalibrationRow> rows) {
  return table_csv(vision_calibration_table(rows));
}

} // namespace hazsim
