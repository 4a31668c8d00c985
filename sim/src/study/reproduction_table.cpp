#include "hazsim/study/reproduction_table.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/study/family.hpp"
#include "hazsim/study/generated_scenario.hpp"
#include "hazsim/study/paper_claims.hpp"
#include "hazsim/study/study_report.hpp"

#include "hazsim/io/table_text.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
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
std::string gain_cell(const ReproductionColumn& column, const ClaimsSubject& subject, std::string_view modality) {
  std::vector<double> gains;
  for (const SweepOutcomes& sweep : column.sweeps) {
    if (const auto gain = mean_gain(sweep, subject.planner, modality, subject.reference)) {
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

std::string claim_cell(const ReproductionColumn& column, const ClaimsSubject& subject, std::size_t claim) {
  const ClaimTally tally = tally_claims(pointers(column), subject.planner)[claim];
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

// What the gains are taken over, in words.
std::string reference_name(const ClaimsSubject& subject) {
  return subject.reference ? subject.reference->name() : "shortest-path";
}

} // namespace

CellReference ClaimsSubject::parse_reference(const std::string& text, std::string_view option) {
  const std::size_t slash = text.rfind('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 == text.size()) {
    throw UsageError(fmt::format("{} {}: give the reference as LABEL/MODALITY, e.g. shortest-path/no-sensor", option,
                                 text));
  }
  return {text.substr(0, slash), text.substr(slash + 1)};
}

void check_cells_exist(const std::vector<ReproductionColumn>& columns, std::string_view label,
                       std::string_view modality, std::string_view option) {
  std::vector<std::string> seen;
  for (const ReproductionColumn& column : columns) {
    for (const SweepOutcomes& sweep : column.sweeps) {
      for (const SweepCellOutcome& cell : sweep.cells) {
        if (cell.planner == label && (modality.empty() || cell.modality == modality)) {
          return;
        }
        const std::string name = modality.empty() ? cell.planner : cell.planner + "/" + cell.modality;
        if (std::find(seen.begin(), seen.end(), name) == seen.end()) {
          seen.push_back(name);
        }
      }
    }
  }
  const std::string asked = modality.empty() ? std::string(label) : fmt::format("{}/{}", label, modality);
  throw UsageError(fmt::format("{} {}: no sweep has such cells (they have {}){}", option, asked,
                               fmt::join(seen.begin(), seen.begin() + std::min<std::size_t>(seen.size(), 8), ", "),
                               seen.size() > 8 ? ", …" : ""));
}

ExportTable reproduction_table(const std::vector<ReproductionColumn>& columns, const ClaimsSubject& subject) {
  struct Row {
    std::string label, paper;
    std::function<std::string(const ReproductionColumn&)> cell;
  };
  // The paper's numbers are risk-aware's over shortest-path: another pair's row has none.
  const bool papers_pair = subject.planner == "risk-aware" &&
                           (!subject.reference || (subject.reference->label == "shortest-path"));
  const std::string over = reference_name(subject);
  const auto gain = [subject](std::string_view modality) {
    return [subject, modality](const ReproductionColumn& c) { return gain_cell(c, subject, modality); };
  };
  auto rows = std::make_shared<std::vector<Row>>(std::vector<Row>{
      {fmt::format("VL-10's gain over {} (points, mean over τ)", over), papers_pair ? "+19" : "—", gain("VL-10")},
      {"vision's gain", "—", gain("vision")},
      {"VLt-10's gain (tempered, beyond the paper)", "—", gain("VLt-10")},
      {"the oracle's gain (the headroom)", "—", gain("oracle")},
  });
  for (std::size_t claim = 0; claim < paper_claims().size(); ++claim) {
    rows->push_back({std::string(paper_claims()[claim].statement), std::string(paper_claims()[claim].paper),
                     [claim, subject](const ReproductionColumn& c) { return claim_cell(c, subject, claim); }});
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

std::string reproduction_table_markdown(const std::vector<ReproductionColumn>& columns, const ClaimsSubject& subject) {
  std::string md = table_markdown(reproduction_table(columns, subject));
  bool surrogate = false;
  for (const ReproductionColumn& column : columns) {
    for (const SweepOutcomes& sweep : column.sweeps) {
      surrogate = surrogate || sweep.vision_source == "surrogate";
    }
  }
  const std::string over = subject.reference ? "the " + reference_name(subject) + " cell's"
                                              : "the baseline's (each sweep's own, shortest-path in the paper's)";
  md += fmt::format("\nGains: {}'s success rate minus {} at the same τ over the same runs, averaged over τ; a study "
                    "gives the mean over its scenarios and [first, third quartile]. Claims are {}'s. "
                    "Claims: ✓ supported, ✗ contradicted by an exact McNemar test at p < {} over the paired runs (the "
                    "rest undecided), counted over τ for one scenario and as shares of scenario × τ for a study.{}\n",
                    subject.planner, over, subject.planner, kClaimSignificance,
                    surrogate ? " Vision estimates come from the calibrated SURROGATE of the CNN, not a real network."
                              : "");
  return md;
}

} // namespace hazsim
