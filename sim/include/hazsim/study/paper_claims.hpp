#pragma once
//! \file paper_claims.hpp
//! The paper's claims about its Fig. 8 (Sec. VIII-C), checked on sweeps with paired tests. For the
//! paper's planner (label `risk-aware`) at one τ of one scenario, each claim is
//!   supported     when the comparisons it needs are significant in its direction,
//!   contradicted  when one of them is significant the other way,
//!   undecided     otherwise,
//! with the exact McNemar test at level 0.05 over the sweep's paired runs. The claims, as tested:
//!   no-sensor-lowest   every sensing modality (vision, L-k, VL-k, VLt-k) above no-sensor
//!   vision-above-language   vision above language alone (the L-k with the fewest words)
//!   vl10-best          VL-10 has the highest rate among the sensing modalities, and is above vision
//!                      (contradicted when some sensing modality is above it)
//!   full-knowledge-below-vl10   VL-10 above full-knowledge (the paper: "sometimes")
//! and the headline, VL-10's mean gain over the shortest-path baseline (the paper: +19 points).

#include "hazsim/scenario/cell_reference.hpp"
#include "hazsim/study/sweep_outcomes.hpp"

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hazsim {

enum class ClaimVerdict { supported, contradicted, undecided, not_applicable };

//! One of the paper's claims.
struct PaperClaim {
  std::string_view key;       //!< "no-sensor-lowest", …
  std::string_view statement; //!< the claim in words
  std::string_view paper;     //!< what the paper reports
};

//! The four claims, in the order above.
const std::array<PaperClaim, 4>& paper_claims();

//! The significance level of every paired test here.
inline constexpr double kClaimSignificance = 0.05;

//! The verdict of claim `claim` (index into paper_claims()) on one sweep at τ = `tau`;
//! not_applicable when the sweep lacks a cell the claim needs.
ClaimVerdict claim_verdict(const SweepOutcomes& sweep, std::size_t claim, int tau,
                           std::string_view planner = "risk-aware");

//! Shares of verdicts over several (sweep, τ).
struct ClaimTally {
  std::size_t supported = 0, contradicted = 0, undecided = 0;
  std::size_t decided_or_not() const { return supported + contradicted + undecided; }
};

//! The tally of every claim over every τ of every sweep.
std::array<ClaimTally, 4> tally_claims(const std::vector<const SweepOutcomes*>& sweeps,
                                       std::string_view planner = "risk-aware");

//! The mean over τ of a modality's gain in one sweep (nullopt without its cells): over the sweep's
//! own baseline, or with `reference` (a planner label and modality) over that cell at each τ,
//! paired run by run.
std::optional<double> mean_gain(const SweepOutcomes& sweep, std::string_view planner, std::string_view modality,
                                const std::optional<CellReference>& reference = std::nullopt);

} // namespace hazsim
