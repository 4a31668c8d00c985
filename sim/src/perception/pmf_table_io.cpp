#include "hazsim/perception/pmf_table_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace hazsim {

void write_estimates(const h5::Node& group, std::string_view pmf_name, const std::vector<std::int8_t>& prediction,
                     const std::vector<DangerPmf>& pmfs) {
  std::vector<double> flat;
  flat.reserve(pmfs.size() * kDangerLevels);
  for (const DangerPmf& pmf : pmfs) {
    flat.insert(flat.end(), pmf.begin(), pmf.end());
  }
  group.write("prediction", prediction);
  group.write(pmf_name, flat, {pmfs.size(), static_cast<hsize_t>(kDangerLevels)});
}

void read_estimates(const h5::Node& group, std::string_view pmf_name, std::size_t count,
                    std::vector<std::int8_t>& prediction, std::vector<DangerPmf>& pmfs) {
  prediction = group.read_shaped<std::int8_t>("prediction", {count});
  const auto flat = group.read_shaped<double>(pmf_name, {count, static_cast<hsize_t>(kDangerLevels)});
  pmfs.assign(count, DangerPmf{});
  for (std::size_t i = 0; i < count; ++i) {
    if (prediction[i] < 0 || prediction[i] > kDangerLevels) {
      group.fail("prediction", "row " + std::to_string(i) + ": level " + std::to_string(prediction[i]) +
                                   " outside 0..5");
    }
    double total = 0;
    for (std::size_t d = 0; d < kDangerLevels; ++d) {
      const double value = flat[i * kDangerLevels + d];
      if (!std::isfinite(value) || value < 0) {
        group.fail(pmf_name, "row " + std::to_string(i) + ": negative or non-finite value");
      }
      pmfs[i][d] = value;
      total += value;
    }
    if (prediction[i] != 0 && std::abs(total - 1.0) > 1e-9) {
      group.fail(pmf_name, fmt::format("row {}: does not sum to 1 within 1e-9 (sum {:.17g})", i, total));
    }
    // A row without an estimate holds no PMF; a non-zero one means the two datasets disagree.
    if (prediction[i] == 0 && total != 0) {
      group.fail(pmf_name, fmt::format("row {}: has no prediction (level 0) but non-zero values", i));
    }
  }
}

} // namespace hazsim
