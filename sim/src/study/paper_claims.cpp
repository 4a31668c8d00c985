#include "hazsim/study/paper_claims.hpp"

#include <algorithm>

namespace hazsim {

const std::array<PaperClaim, 4>& paper_claims() {
  static const std::array<PaperClaim, 4> claims{{
      {"no-sensor-lowest", "no-sensor is the lowest: every sensing modality is above it",
       "lowest for every τ"},
      {"vision-above-language", "vision alone is above language alone", "consistently above"},
      {"vl10-best", "VL-10 is the best sensing modality (highest, and above vision)",
       "highest in every scenario"},
      {"full-knowledge-below-vl10", "full-knowledge is below VL-10", "sometimes"},
  }};
  return claims;
}

namespace {

bool sensing(std::string_view modality) {
  return modality != "no-sensor" && modality != "full-knowledge" && modality != "oracle";
}

// +1 when a is significantly above b, −1 when significantly below, 0 otherwise.
int direction(const SweepOutcomes& sweep, std::size_t a, std::size_t b) {
  const PairedComparison comparison = sweep.compare(a, b);
  if (comparison.mcnemar_p >= kClaimSignificance || comparison.difference == 0) {
    return 0;
  }
  return comparison.difference > 0 ? 1 : -1;
}

// Every cell of `planner` at τ whose modality passes `keep`.
std::vector<std::size_t> cells_where(const SweepOutcomes& sweep, std::string_view planner, int tau,
                                     bool (*keep)(std::string_view)) {
  std::vector<std::size_t> cells;
  for (std::size_t c = 0; c < sweep.cells.size(); ++c) {
    if (sweep.cells[c].planner == planner && sweep.cells[c].tau == tau && keep(sweep.cells[c].modality)) {
      cells.push_back(c);
    }
  }
  return cells;
}

// The language-alone cell with the fewest words.
std::optional<std::size_t> language_alone(const SweepOutcomes& sweep, std::string_view planner, int tau) {
  std::optional<std::size_t> best;
  int fewest = 0;
  for (std::size_t c : cells_where(sweep, planner, tau, [](std::string_view m) { return m.starts_with("L-"); })) {
    const int words = std::stoi(sweep.cells[c].modality.substr(2));
    if (!best || words < fewest) {
      best = c;
      fewest = words;
    }
  }
  return best;
}

ClaimVerdict all_above(const SweepOutcomes& sweep, std::size_t upper_of, const std::vector<std::size_t>& others,
                       bool others_above) {
  bool all = !others.empty();
  for (std::size_t other : others) {
    const int d = others_above ? direction(sweep, other, upper_of) : direction(sweep, upper_of, other);
    if (d < 0) {
      return ClaimVerdict::contradicted;
    }
    all = all && d > 0;
  }
  return all ? ClaimVerdict::supported : ClaimVerdict::undecided;
}

} // namespace

ClaimVerdict claim_verdict(const SweepOutcomes& sweep, std::size_t claim, int tau, std::string_view planner) {
  const auto none = sweep.find(planner, "no-sensor", tau);
  const auto vision = sweep.find(planner, "vision", tau);
  const auto vl10 = sweep.find(planner, "VL-10", tau);
  switch (claim) {
  case 0: {
    const std::vector<std::size_t> sensors = cells_where(sweep, planner, tau, sensing);
    return none && !sensors.empty() ? all_above(sweep, *none, sensors, true) : ClaimVerdict::not_applicable;
  }
  case 1: {
    const auto language = language_alone(sweep, planner, tau);
    return vision && language ? all_above(sweep, *vision, {*language}, false) : ClaimVerdict::not_applicable;
  }
  case 2: {
    if (!vl10 || !vision) {
      return ClaimVerdict::not_applicable;
    }
    bool highest = true;
    for (std::size_t other : cells_where(sweep, planner, tau, sensing)) {
      if (other == *vl10) {
        continue;
      }
      if (direction(sweep, other, *vl10) > 0) {
        return ClaimVerdict::contradicted;
      }
      highest = highest && sweep.cells[other].rate <= sweep.cells[*vl10].rate;
    }
    return highest && direction(sweep, *vl10, *vision) > 0 ? ClaimVerdict::supported : ClaimVerdict::undecided;
  }
  case 3: {
    const auto full = sweep.find(planner, "full-knowledge", tau);
    return vl10 && full ? all_above(sweep, *vl10, {*full}, false) : ClaimVerdict::not_applicable;
  }
  default: return ClaimVerdict::not_applicable;
  }
}

std::array<ClaimTally, 4> tally_claims(const std::vector<const SweepOutcomes*>& sweeps, std::string_view planner) {
  std::array<ClaimTally, 4> tallies{};
  for (const SweepOutcomes* sweep : sweeps) {
    for (int tau : sweep->taus()) {
      for (std::size_t claim = 0; claim < tallies.size(); ++claim) {
        switch (claim_verdict(*sweep, claim, tau, planner)) {
        case ClaimVerdict::supported: ++tallies[claim].supported; break;
        case ClaimVerdict::contradicted: ++tallies[claim].contradicted; break;
        case ClaimVerdict::undecided: ++tallies[claim].undecided; break;
        case ClaimVerdict::not_applicable: break;
        }
      }
    }
  }
  return tallies;
}

std::optional<double> mean_gain(const SweepOutcomes& sweep, std::string_view planner, std::string_view modality,
                                const std::optional<CellReference>& reference) {
  double total = 0;
  std::size_t count = 0;
  for (std::size_t c = 0; c < sweep.cells.size(); ++c) {
    const SweepCellOutcome& cell = sweep.cells[c];
    if (cell.planner != planner || cell.modality != modality) {
      continue;
    }
    if (!reference) {
      if (cell.baseline) {
        total += cell.gain.difference;
        ++count;
      }
    } else if (const auto other = sweep.find(reference->label, reference->modality, cell.tau); other && *other != c) {
      total += sweep.compare(c, *other).difference;
      ++count;
    }
  }
  if (count == 0) {
    return std::nullopt;
  }
  return total / static_cast<double>(count);
}

} // namespace hazsim
