#include "hazsim/engine/cell_stopping.hpp"

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/scenario/experiment.hpp"

namespace hazsim {

std::vector<std::uint8_t> cells_still_running(const Experiment& experiment, std::span<const CellTotals> totals) {
  std::vector<std::uint8_t> running(totals.size(), 1);
  if (const std::optional<double> target = experiment.scenario().precision) {
    for (std::size_t c = 0; c < totals.size(); ++c) {
      running[c] = totals[c].runs == 0 || sequence_half_width(totals[c].successes, totals[c].runs) > *target ? 1 : 0;
    }
  }
  return running;
}

} // namespace hazsim
