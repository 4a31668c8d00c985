#include "hazsim/study/sweep_outcomes.hpp"

#include "hazsim/io/h5.hpp"
#include "hazsim/results/results_file.hpp"

#include <algorithm>

namespace hazsim {

std::optional<std::size_t> SweepOutcomes::find(std::string_view planner, std::string_view modality, int tau) const {
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].planner == planner && cells[c].modality == modality && cells[c].tau == tau) {
      return c;
    }
  }
  return std::nullopt;
}

PairedComparison SweepOutcomes::compare(std::size_t a, std::size_t b) const {
  PairedCounts counts;
  // A cell's runs are a prefix of the sweep's (a precision target may stop it early): the pairs
  // are the runs both cells simulated.
  const std::uint64_t both = std::min(success[a].size(), success[b].size());
  for (std::size_t r = 0; r < both; ++r) {
    counts.add(success[a][r] != 0, success[b][r] != 0);
  }
  return compare_paired(counts);
}

std::vector<int> SweepOutcomes::taus() const {
  std::vector<int> taus;
  for (const SweepCellOutcome& cell : cells) {
    if (std::find(taus.begin(), taus.end(), cell.tau) == taus.end()) {
      taus.push_back(cell.tau);
    }
  }
  return taus;
}

SweepOutcomes read_sweep_outcomes(const std::filesystem::path& results) {
  const h5::Node file = h5::open_layout(results, kResultsFiletype, kResultsVersion);
  SweepOutcomes outcomes;
  outcomes.file = results;
  outcomes.scenario = file.string_attribute("scenario_name");
  outcomes.vision_source = file.string_attribute("vision_source");
  outcomes.runs = static_cast<std::uint64_t>(file.int_attribute("runs"));
  if (file.string_attribute("records") != "all") {
    file.fail("records", "holds no runs (records \"none\"): paired comparisons need every run's record");
  }
  const h5::Node cells = file.group("cells");
  const std::vector<std::string> planner = cells.read_strings("planner");
  const std::size_t count = planner.size();
  const std::vector<std::string> modality = cells.read_strings("modality");
  const auto tau = cells.read_shaped<std::int32_t>("tau", {count});
  const auto runs = cells.read_shaped<std::uint64_t>("runs", {count});
  const auto successes = cells.read_shaped<std::uint64_t>("successes", {count});
  const auto rate = cells.read_shaped<double>("rate", {count});
  const auto low = cells.read_shaped<double>("ci_low", {count}), high = cells.read_shaped<double>("ci_high", {count});
  const auto baseline = cells.read_shaped<std::int64_t>("baseline", {count});
  const auto difference = cells.read_shaped<double>("difference", {count});
  const auto difference_low = cells.read_shaped<double>("difference_ci_low", {count});
  const auto difference_high = cells.read_shaped<double>("difference_ci_high", {count});
  const auto mcnemar = cells.read_shaped<double>("mcnemar_p", {count});
  const auto success = file.group("runs").read_shaped<std::uint8_t>("success", {outcomes.runs, count});
  for (std::size_t c = 0; c < count; ++c) {
    SweepCellOutcome cell{planner[c], modality[c], tau[c], runs[c], successes[c], rate[c], {low[c], high[c]}, {}, 0,
                          {difference[c], {difference_low[c], difference_high[c]}, mcnemar[c]}};
    if (baseline[c] >= 0 && static_cast<std::size_t>(baseline[c]) < count) {
      cell.baseline = static_cast<std::size_t>(baseline[c]);
      cell.baseline_rate = rate[*cell.baseline];
    }
    outcomes.cells.push_back(std::move(cell));
    std::vector<std::uint8_t> column(std::min(runs[c], outcomes.runs)); // the runs it simulated
    for (std::uint64_t r = 0; r < column.size(); ++r) {
      column[r] = success[r * count + c];
    }
    outcomes.success.push_back(std::move(column));
  }
  return outcomes;
}

} // namespace hazsim
