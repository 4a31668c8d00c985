#include "hazsim/study/reproduction_table.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/study/family.hpp"
#include "hazsim/study/generated_scenario.hpp"
#include "hazsim/study/paper_claims.hpp"
#include "hazsim/study/study_report.hpp"

#include "hazsim/io/table_text.hpp"

#include <fmt/format.h>

#include <functional>
#include <memory>

namespace hazsim {
namespace fs = std::filesystem;

ReproductionColumn reproduction_column(const std::string& name, const fs::path& path) {
  ReproductionColumn column{name, false, {}};
  if (fs::is_directory(path) && fs::exists(path / "family.toml")) {
    const FamilySpec family = load_family(path / "family.toml");
    column.study = true;
    for (std::uint32_t index = 0; index < family.count; ++index) {
      column.sweeps.push_back(read_sweep_outcomes(path / "sweeps" / scenario_number(index, family.count) / "results.h5"));
    }
    return column;
  }
  const fs::path results = fs::is_directory(path) ? path / "results.h5" : path;
  if (!fs::exists(results)) {
    throw InputError(path.string(), "", "neither a sweep's results.h5 nor a study's directory (no family.toml)");
  }
  column.sweeps.push_back(read_sweep_outcomes(results));
  return column;
}

namespace {

std::vector<const SweepOutcomes*> pointers(const ReproductionColumn& column) {
  std::vector<const SweepOutcomes*> sweeps;
  for (const SweepOutcomes& sweep : column.sweeps) {
    sweeps.push_back(&sweep);
  }
  return sweeps;
}

// A modality's mean gain in points: one sweep's, or the mean and quartiles across a study.
std::string gain_cell(const ReproductionColumn& column, std::string_view modality) {
  std::vector<double> gains;
  for (const SweepOutcomes& sweep : column.sweeps) {
    if (const auto gain = mean_gain(sweep, "risk-aware", modality)) {
      gains.push_back(100 * *gain);
    }
  }
  if (gains.empty()) {
    return "—";
  }
  if (!column.study) {
    return fmt::format("{:+.1f}", gains.front());
  }
  double total = 0;
  for (double g : gains) {
    total += g;
  }
  return fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]", total / static_cast<double>(gains.size()), quantile(gains, 0.25),
                     quantile(gains, 0.75));
}

std::string claim_cell(const ReproductionColumn& column, std::size_t claim) {
  const ClaimTally tally = tally_claims(pointers(column))[claim];
  const std::size_t cases = tally.decided_or_not();
  if (cases == 0) {
    return "—";
  }
  if (!column.study) {
    return fmt::format("{} ✓ {} ✗ of {} τ", tally.supported, tally.contradicted, cases);
  }
  const auto share = [cases](std::size_t count) {
    return 100.0 * static_cast<double>(count) / static_cast<double>(cases);
  };
  return fmt::format("{:.0f} % ✓ {:.0f} % ✗ of {}", share(tally.supported), share(tally.contradicted), cases);
}

} // namespace

ExportTable reproduction_table(const std::vector<ReproductionColumn>& columns) {
  struct Row {
    std::string label, paper;
    std::function<std::string(const ReproductionColumn&)> cell;
  };
  auto rows = std::make_shared<std::vector<Row>>(std::vector<Row>{
      {"VL-10's gain over shortest-path (points, mean over τ)", "+19",
       [](const ReproductionColumn& c) { return gain_cell(c, "VL-10"); }},
      {"vision's gain", "—", [](const ReproductionColumn& c) { return gain_cell(c, "vision"); }},
      {"VLt-10's gain (tempered, beyond the paper)", "—", [](const ReproductionColumn& c) { return gain_cell(c, "VLt-10"); }},
      {"the oracle's gain (the headroom)", "—", [](const ReproductionColumn& c) { return gain_cell(c, "oracle"); }},
  });
  for (std::size_t claim = 0; claim < paper_claims().size(); ++claim) {
    rows->push_back({std::string(paper_claims()[claim].statement), std::string(paper_claims()[claim].paper),
                     [claim](const ReproductionColumn& c) { return claim_cell(c, claim); }});
  }
  ExportTable table{"reproducing_the_paper", rows->size(), {}, {"row"}};
  // The rows own their texts; the table keeps them alive.
  table.columns.push_back(text_column("row", [rows](std::size_t r) { return (*rows)[r].label; }).titled(""));
  table.columns.push_back(text_column("paper", [rows](std::size_t r) { return (*rows)[r].paper; }).titled("the paper"));
  for (const ReproductionColumn& column : columns) {
    table.columns.push_back(text_column(column.name, [rows, &column](std::size_t r) { return (*rows)[r].cell(column); }));
  }
  return table;
}

std::string reproduction_table_markdown(const std::vector<ReproductionColumn>& columns) {
  std::string md = table_markdown(reproduction_table(columns));
  bool surrogate = false;
  for (const ReproductionColumn& column : columns) {
    for (const SweepOutcomes& sweep : column.sweeps) {
      surrogate = surrogate || sweep.vision_source == "surrogate";
    }
  }
  md += fmt::format("\nGains: risk-aware's success rate minus the shortest-path baseline's at the same τ over the same "
                    "runs, averaged over τ; a study gives the mean over its scenarios and [first, third quartile]. "
                    "Claims: ✓ supported, ✗ contradicted by an exact McNemar test at p < {} over the paired runs (the "
                    "rest undecided), counted over τ for one scenario and as shares of scenario × τ for a study.{}\n",
                    kClaimSignificance,
                    surrogate ? " Vision estimates come from the calibrated SURROGATE of the CNN, not a real network."
                              : "");
  return md;
}

} // namespace hazsim
