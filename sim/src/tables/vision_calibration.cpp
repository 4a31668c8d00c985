#include "hazsim/tables/vision_calibration.hpp"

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

std::string vision_calibration_csv(std::span<const VisionCalibrationRow> rows) {
  std::string csv = "row,calibrated_on,top1_expected,rmse_expected,off1_expected,top1_test,rmse_test,off1_test,sigma,"
                    "lapse,temperature\n";
  for (const VisionCalibrationRow& r : rows) {
    csv += fmt::format("{},{},{:.2f},{:.4f},{:.2f},{:.2f},{:.4f},{:.2f},{:.6f},{:.6f},{:.6f}\n", r.row,
                       calibration_name(r.calibrated_on), 100 * r.expected_test.top1, r.expected_test.rmse,
                       100 * r.expected_test.off_by_one, 100 * r.realised_test.top1, r.realised_test.rmse,
                       100 * r.realised_test.off_by_one, r.parameters.noise_sd, r.parameters.lapse_rate,
                       r.parameters.temperature);
  }
  return csv;
}

} // namespace hazsim
