#include "hazsim/study/study_report.hpp"

#include "hazsim/io/text_file.hpp"
#include "hazsim/io/table_csv.hpp"
#include "hazsim/io/table_text.hpp"
#include "hazsim/study/paper_claims.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

// study.csv: every cell of every member.
ExportTable study_table(const std::vector<std::pair<const StudyMember*, const SweepCellOutcome*>>& cells) {
  const auto member = [&cells](std::size_t r) -> const StudyMember& { return *cells[r].first; };
  const auto cell = [&cells](std::size_t r) -> const SweepCellOutcome& { return *cells[r].second; };
  // The baseline itself has no gain: its fields are NULL rather than a misleading 0.
  const auto gain_field = [cell](auto field) {
    return [cell, field](std::size_t r) { return cell(r).baseline ? std::optional<double>(field(cell(r))) : std::nullopt; };
  };
  ExportTable table{"study", cells.size(), {}, {"scenario", "variant", "planner", "modality", "tau"}};
  table.columns = {
      text_column("scenario", [member](std::size_t r) { return member(r).number; }),
      text_column("variant", [member](std::size_t r) { return member(r).variant; }),
      text_column("planner", [cell](std::size_t r) { return cell(r).planner; }),
      text_column("modality", [cell](std::size_t r) { return cell(r).modality; }),
      integer_column("tau", [cell](std::size_t r) { return cell(r).tau; }),
      integer_column("runs", [cell](std::size_t r) { return static_cast<std::int64_t>(cell(r).runs); }),
      integer_column("successes", [cell](std::size_t r) { return static_cast<std::int64_t>(cell(r).successes); }),
      real_column("rate", [cell](std::size_t r) { return cell(r).rate; }),
      real_column("ci_low", [cell](std::size_t r) { return cell(r).interval.low; }),
      real_column("ci_high", [cell](std::size_t r) { return cell(r).interval.high; }),
      optional_real_column("baseline_rate", gain_field([](const SweepCellOutcome& c) { return c.baseline_rate; })),
      optional_real_column("gain", gain_field([](const SweepCellOutcome& c) { return c.gain.difference; })),
      optional_real_column("gain_ci_low", gain_field([](const SweepCellOutcome& c) { return c.gain.difference_interval.low; })),
      optional_real_column("gain_ci_high",
                           gain_field([](const SweepCellOutcome& c) { return c.gain.difference_interval.high; })),
      optional_real_column("mcnemar_p", gain_field([](const SweepCellOutcome& c) { return c.gain.mcnemar_p; })),
  };
  return table;
}

std::vector<std::pair<const StudyMember*, const SweepCellOutcome*>> every_cell(const StudyOutcome& outcome) {
  std::vector<std::pair<const StudyMember*, const SweepCellOutcome*>> cells;
  for (std::size_t m = 0; m < outcome.outcomes.size(); ++m) {
    for (const SweepCellOutcome& cell : outcome.outcomes[m].cells) {
      cells.emplace_back(&outcome.members[m], &cell);
    }
  }
  return cells;
}

// study_gains.csv, and (for one variant, with the share of the oracle's headroom) study.md's table.
} // namespace

ExportTable study_gains_table(const std::vector<const GainDistribution*>& gains) {
  const auto gain = [&gains](std::size_t r) -> const GainDistribution& { return *gains[r]; };
  const auto points_of = [gain](double GainDistribution::*field) {
    return [gain, field](std::size_t r) { return gain(r).*field; };
  };
  ExportTable table{"study_gains", gains.size(), {}, {"variant", "planner", "modality"}};
  table.columns = {
      text_column("variant", [gain](std::size_t r) { return gain(r).variant; }),
      text_column("planner", [gain](std::size_t r) { return gain(r).planner; }),
      text_column("modality", [gain](std::size_t r) { return gain(r).modality; }),
      integer_column("scenarios", [gain](std::size_t r) { return static_cast<std::int64_t>(gain(r).scenarios); }),
      real_column("mean", points_of(&GainDistribution::mean)).titled("mean gain").shown(signed_points(1)),
      real_column("q1", points_of(&GainDistribution::q1)).shown(signed_points(1)),
      real_column("median", points_of(&GainDistribution::median)).shown(signed_points(1)),
      real_column("q3", points_of(&GainDistribution::q3)).shown(signed_points(1)),
      real_column("min", points_of(&GainDistribution::min)).shown(signed_points(1)).for_machines_only(),
      real_column("max", points_of(&GainDistribution::max)).shown(signed_points(1)),
      real_column("oracle_headroom", points_of(&GainDistribution::oracle_headroom)).for_machines_only(),
      optional_real_column("share_of_headroom",
                           [gain](std::size_t r) {
                             return gain(r).oracle_headroom > 1e-12
                                        ? std::optional(gain(r).mean / gain(r).oracle_headroom)
                                        : std::nullopt;
                           })
          .titled("share of oracle headroom")
          .shown(percent(0)),
  };
  return table;
}

namespace {

struct ClaimRow {
  std::string variant;
  std::size_t claim = 0;
  ClaimTally tally;
};

std::vector<ClaimRow> claim_rows(const StudyOutcome& outcome, const std::vector<std::string>& variants) {
  std::vector<ClaimRow> rows;
  for (const std::string& variant : variants) {
    const auto tallies = tally_claims(outcomes_of(outcome, variant));
    for (std::size_t c = 0; c < tallies.size(); ++c) {
      rows.push_back({variant, c, tallies[c]});
    }
  }
  return rows;
}

// study_claims.csv, and (for one variant, as shares of the cases) study.md's claims table.
ExportTable claims_table(const std::vector<ClaimRow>& rows) {
  const auto row_of = [&rows](std::size_t r) -> const ClaimRow& { return rows[r]; };
  const auto count = [row_of](std::size_t ClaimTally::*field) {
    return [row_of, field](std::size_t r) { return static_cast<std::int64_t>(row_of(r).tally.*field); };
  };
  ExportTable table{"study_claims", rows.size(), {}, {"variant", "claim"}};
  table.columns = {
      text_column("variant", [row_of](std::size_t r) { return row_of(r).variant; }).for_machines_only(),
      text_column("claim", [row_of](std::size_t r) { return std::string(paper_claims()[row_of(r).claim].key); })
          .for_machines_only(),
      text_column("statement", [row_of](std::size_t r) { return std::string(paper_claims()[row_of(r).claim].statement); })
          .titled("claim")
          .for_machines_only(),
      text_column("paper", [row_of](std::size_t r) { return std::string(paper_claims()[row_of(r).claim].paper); })
          .titled("the paper")
          .for_machines_only(),
      integer_column("supported", count(&ClaimTally::supported)).for_machines_only(),
      integer_column("contradicted", count(&ClaimTally::contradicted)).for_machines_only(),
      integer_column("undecided", count(&ClaimTally::undecided)).for_machines_only(),
      integer_column("cases", [row_of](std::size_t r) { return static_cast<std::int64_t>(row_of(r).tally.decided_or_not()); })
          .for_machines_only(),
  };
  return table;
}

// The claims table study.md shows: the statement, the paper, and the tallies as shares.
ExportTable claims_shares_table(const std::vector<ClaimRow>& rows) {
  ExportTable table = claims_table(rows);
  const auto row_of = [&rows](std::size_t r) -> const ClaimRow& { return rows[r]; };
  const auto share = [row_of](std::size_t ClaimTally::*field) {
    return [row_of, field](std::size_t r) -> std::optional<double> {
      const ClaimTally& t = row_of(r).tally;
      return t.decided_or_not() == 0 ? std::nullopt
                                     : std::optional(static_cast<double>(t.*field) / static_cast<double>(t.decided_or_not()));
    };
  };
  std::vector<ExportColumn> shown;
  for (const ExportColumn& column : table.columns) {
    if (column.name == "statement" || column.name == "paper") {
      ExportColumn visible = column;
      visible.for_people = true;
      shown.push_back(visible);
    }
  }
  const auto as_share = [](const ExportValue& v) { return fmt::format("{:.0f} %", 100 * std::get<double>(v)); };
  shown.push_back(optional_real_column("supported", share(&ClaimTally::supported)).shown(as_share));
  shown.push_back(optional_real_column("contradicted", share(&ClaimTally::contradicted)).shown(as_share));
  shown.push_back(optional_real_column("undecided", share(&ClaimTally::undecided)).shown(as_share));
  shown.push_back(integer_column("cases", [row_of](std::size_t r) {
    return static_cast<std::int64_t>(row_of(r).tally.decided_or_not());
  }));
  table.columns = std::move(shown);
  return table;
}

// The runs the cells took: one number, or with precision targets or comparisons (which stop cells
// early, docs/semantics.md §6.4, §6.5) their range and the missions in all.
std::string runs_sentence(const StudyOutcome& outcome) {
  std::uint64_t fewest = std::numeric_limits<std::uint64_t>::max(), most = 0, missions = 0, cap = 0;
  for (const SweepOutcomes& sweep : outcome.outcomes) {
    cap = std::max(cap, sweep.runs);
    for (const SweepCellOutcome& cell : sweep.cells) {
      fewest = std::min(fewest, cell.runs);
      most = std::max(most, cell.runs);
      missions += cell.runs;
    }
  }
  if (most == 0 || fewest == most) {
    return fmt::format("runs per cell: {}", most);
  }
  return fmt::format("runs per cell: {} to {} (cells stopped by their precision target or comparisons, at most {}), "
                     "{} missions in all",
                     fewest, most, cap, missions);
}

std::string markdown(const FamilySpec& family, const StudyOutcome& outcome, const std::vector<GainDistribution>& gains) {
  const GeneratorSpec& generator = family.generator;
  std::string md = fmt::format("# Study `{}`\n\n{}\n\n", family.name, family.description);
  md += fmt::format("- family file: `{}`; base scenario: `{}`\n", family.file.string(), family.base.string());
  md += fmt::format("- generator `{}`, seed {} (fixed in the family file before any run), {} scenarios; variants: {}\n",
                    generator_kind_name(generator.kind), generator.seed, family.count,
                    fmt::join(variant_names(family), ", "));
  md += fmt::format("- {} sweeps ({} simulated now, {} reused as they were); {}\n", outcome.members.size(),
                    outcome.simulated, outcome.reused, runs_sentence(outcome));
  if (outcome.vision_source == "surrogate") {
    md += "- vision estimates come from the calibrated SURROGATE of the CNN, not from a real network\n";
  }
  md += "\nGain: a cell's success rate minus the shortest-path baseline's at the same τ, in points, over the "
        "same runs; each scenario's gain is its mean over τ. Oracle headroom: the oracle's gain, the most that "
        "knowing every vertex's true danger PMF buys.\n";
  for (const std::string& variant : variants_of(outcome)) {
    md += fmt::format("\n## Variant `{}`\n\n", variant);
    std::vector<const GainDistribution*> of_variant;
    for (const GainDistribution& g : gains) {
      if (g.variant == variant) {
        of_variant.push_back(&g);
      }
    }
    md += table_markdown(study_gains_table(of_variant));
    md += fmt::format("\nThe paper's claims, over scenario × τ (exact McNemar, p < {}):\n\n", kClaimSignificance);
    md += table_markdown(claims_shares_table(claim_rows(outcome, {variant})));
  }
  md += "\nEvery scenario is in `scenarios/`, and `hazsim sweep scenarios/NNN.toml` gives the numbers above for it; "
        "`study.csv` has every cell.\n";
  return md;
}

} // namespace

namespace {

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) {
    return 0;
  }
  const double position = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (position - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

} // namespace

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return quantile_of_sorted(values, q);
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
      std::sort(values.begin(), values.end());
      g.q1 = quantile_of_sorted(values, 0.25);
      g.median = quantile_of_sorted(values, 0.5);
      g.q3 = quantile_of_sorted(values, 0.75);
      g.min = quantile_of_sorted(values, 0);
      g.max = quantile_of_sorted(values, 1);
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
  std::vector<const GainDistribution*> every_gain;
  for (const GainDistribution& g : gains) {
    every_gain.push_back(&g);
  }
  write_file_atomically(outcome.study_csv, table_csv(study_table(every_cell(outcome))));
  write_file_atomically(outcome.gains_csv, table_csv(study_gains_table(every_gain)));
  write_file_atomically(outcome.claims_csv, table_csv(claims_table(claim_rows(outcome, variants_of(outcome)))));
  write_file_atomically(outcome.markdown, markdown(family, outcome, gains));
}

} // namespace hazsim
