#include "hazsim/study/study_report.hpp"

#include "hazsim/io/file_io.hpp"
#include "hazsim/study/paper_claims.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace hazsim {

namespace {

// The members' outcomes of one variant.
std::vector<const SweepOutcomes*> outcomes_of(const StudyOutcome& outcome, const std::string& variant) {
  std::vector<const SweepOutcomes*> chosen;
  for (std::size_t m = 0; m < outcome.outcomes.size(); ++m) {
    if (outcome.members[m].variant == variant) {
      chosen.push_back(&outcome.outcomes[m]);
    }
  }
  return chosen;
}

std::vector<std::string> variants_of(const StudyOutcome& outcome) {
  std::vector<std::string> variants;
  for (const StudyMember& member : outcome.members) {
    if (std::find(variants.begin(), variants.end(), member.variant) == variants.end()) {
      variants.push_back(member.variant);
    }
  }
  return variants;
}

std::string study_csv(const StudyOutcome& outcome) {
  std::string csv = "scenario,variant,planner,modality,tau,runs,successes,rate,ci_low,ci_high,baseline_rate,gain,"
                    "gain_ci_low,gain_ci_high,mcnemar_p\n";
  for (std::size_t m = 0; m < outcome.outcomes.size(); ++m) {
    const StudyMember& member = outcome.members[m];
    for (const SweepCellOutcome& cell : outcome.outcomes[m].cells) {
      csv += fmt::format("{},{},{},{},{},{},{},{:.6f},{:.6f},{:.6f},", member.number, member.variant, cell.planner,
                         cell.modality, cell.tau, cell.runs, cell.successes, cell.rate, cell.interval.low,
                         cell.interval.high);
      // The baseline itself has no gain: its fields stay empty rather than a misleading 0.
      csv += cell.baseline ? fmt::format("{:.6f},{:.6f},{:.6f},{:.6f},{:.6g}\n", cell.baseline_rate,
                                         cell.gain.difference, cell.gain.difference_interval.low,
                                         cell.gain.difference_interval.high, cell.gain.mcnemar_p)
                           : std::string(",,,,\n");
    }
  }
  return csv;
}

std::string gains_csv(const std::vector<GainDistribution>& gains) {
  std::string csv = "variant,planner,modality,scenarios,mean,q1,median,q3,min,max,oracle_headroom\n";
  for (const GainDistribution& g : gains) {
    csv += fmt::format("{},{},{},{},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", g.variant, g.planner,
                       g.modality, g.scenarios, g.mean, g.q1, g.median, g.q3, g.min, g.max, g.oracle_headroom);
  }
  return csv;
}

std::string claims_csv(const StudyOutcome& outcome) {
  std::string csv = "variant,claim,supported,contradicted,undecided,cases\n";
  for (const std::string& variant : variants_of(outcome)) {
    const auto tallies = tally_claims(outcomes_of(outcome, variant));
    for (std::size_t c = 0; c < tallies.size(); ++c) {
      csv += fmt::format("{},{},{},{},{},{}\n", variant, paper_claims()[c].key, tallies[c].supported,
                         tallies[c].contradicted, tallies[c].undecided, tallies[c].decided_or_not());
    }
  }
  return csv;
}

std::string percent(std::size_t part, std::size_t whole) {
  return whole == 0 ? "—" : fmt::format("{:.0f} %", 100.0 * static_cast<double>(part) / static_cast<double>(whole));
}

std::string markdown(const FamilySpec& family, const StudyOutcome& outcome, const std::vector<GainDistribution>& gains) {
  const GeneratorSpec& generator = family.generator;
  std::string md = fmt::format("# Study `{}`\n\n{}\n\n", family.name, family.description);
  md += fmt::format("- family file: `{}`; base scenario: `{}`\n", family.file.string(), family.base.string());
  md += fmt::format("- generator `{}`, seed {} (fixed in the family file before any run), {} scenarios; variants: {}\n",
                    generator_kind_name(generator.kind), generator.seed, family.count,
                    fmt::join(variant_names(family), ", "));
  md += fmt::format("- {} sweeps ({} simulated now, {} reused as they were); runs per cell: {}\n",
                    outcome.members.size(), outcome.simulated, outcome.reused,
                    outcome.outcomes.empty() ? 0 : outcome.outcomes.front().runs);
  if (outcome.vision_source == "surrogate") {
    md += "- vision estimates come from the calibrated SURROGATE of the CNN, not from a real network\n";
  }
  md += "\nGain: a cell's success rate minus the shortest-path baseline's at the same τ, in points, over the "
        "same runs; each scenario's gain is its mean over τ. Oracle headroom: the oracle's gain, the most that "
        "knowing every vertex's true danger PMF buys.\n";
  for (const std::string& variant : variants_of(outcome)) {
    md += fmt::format("\n## Variant `{}`\n\n", variant);
    md += "| planner | modality | scenarios | mean gain | q1 | median | q3 | max | share of oracle headroom |\n";
    md += "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const GainDistribution& g : gains) {
      if (g.variant != variant) {
        continue;
      }
      const std::string share = g.oracle_headroom > 1e-12 ? fmt::format("{:.0f} %", 100 * g.mean / g.oracle_headroom)
                                                          : std::string("—");
      md += fmt::format("| {} | {} | {} | {:+.1f} | {:+.1f} | {:+.1f} | {:+.1f} | {:+.1f} | {} |\n", g.planner,
                        g.modality, g.scenarios, 100 * g.mean, 100 * g.q1, 100 * g.median, 100 * g.q3, 100 * g.max,
                        share);
    }
    const auto tallies = tally_claims(outcomes_of(outcome, variant));
    md += fmt::format("\nThe paper's claims, over scenario × τ (exact McNemar, p < {}):\n\n", kClaimSignificance);
    md += "| claim | the paper | supported | contradicted | undecided | cases |\n| --- | --- | ---: | ---: | ---: | ---: |\n";
    for (std::size_t c = 0; c < tallies.size(); ++c) {
      const ClaimTally& t = tallies[c];
      md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", paper_claims()[c].statement, paper_claims()[c].paper,
                        percent(t.supported, t.decided_or_not()), percent(t.contradicted, t.decided_or_not()),
                        percent(t.undecided, t.decided_or_not()), t.decided_or_not());
    }
  }
  md += "\nEvery scenario is in `scenarios/`, and `hazsim sweep scenarios/NNN.toml` gives the numbers above for it; "
        "`study.csv` has every cell.\n";
  return md;
}

} // namespace

double quantile(std::vector<double> values, double q) {
  if (values.empty()) {
    return 0;
  }
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

std::vector<GainDistribution> gain_distributions(const StudyOutcome& outcome) {
  std::vector<GainDistribution> gains;
  for (const std::string& variant : variants_of(outcome)) {
    const std::vector<const SweepOutcomes*> sweeps = outcomes_of(outcome, variant);
    std::vector<std::pair<std::string, std::string>> curves; // (planner, modality), first-seen order
    for (const SweepOutcomes* sweep : sweeps) {
      for (const SweepCellOutcome& cell : sweep->cells) {
        const std::pair<std::string, std::string> curve{cell.planner, cell.modality};
        if (cell.baseline && std::find(curves.begin(), curves.end(), curve) == curves.end()) {
          curves.push_back(curve);
        }
      }
    }
    for (const auto& [planner, modality] : curves) {
      std::vector<double> values, headroom;
      for (const SweepOutcomes* sweep : sweeps) {
        if (const auto gain = mean_gain(*sweep, planner, modality)) {
          values.push_back(*gain);
          headroom.push_back(mean_gain(*sweep, planner, "oracle").value_or(0.0));
        }
      }
      GainDistribution g{variant, planner, modality, values.size()};
      double total = 0, total_headroom = 0;
      for (std::size_t k = 0; k < values.size(); ++k) {
        total += values[k];
        total_headroom += headroom[k];
      }
      const double n = static_cast<double>(std::max<std::size_t>(values.size(), 1));
      g.mean = total / n;
      g.oracle_headroom = total_headroom / n;
      g.q1 = quantile(values, 0.25);
      g.median = quantile(values, 0.5);
      g.q3 = quantile(values, 0.75);
      g.min = quantile(values, 0);
      g.max = quantile(values, 1);
      gains.push_back(std::move(g));
    }
  }
  return gains;
}

void write_study_report(const FamilySpec& family, StudyOutcome& outcome, const std::filesystem::path& directory) {
  const std::vector<GainDistribution> gains = gain_distributions(outcome);
  outcome.study_csv = directory / "study.csv";
  outcome.gains_csv = directory / "study_gains.csv";
  outcome.claims_csv = directory / "study_claims.csv";
  outcome.markdown = directory / "study.md";
  write_file_atomically(outcome.study_csv, study_csv(outcome));
  write_file_atomically(outcome.gains_csv, gains_csv(gains));
  write_file_atomically(outcome.claims_csv, claims_csv(outcome));
  write_file_atomically(outcome.markdown, markdown(family, outcome, gains));
}

} // namespace hazsim
