#pragma once
//! \file study_report.hpp
//! What a study writes from its sweeps (columns in docs/data-formats.md):
//!   study.csv         one row per cell and scenario: scenario, variant, planner, modality, τ, runs,
//!                     successes, rate and its Wilson interval, the baseline's rate, the gain over it
//!                     with its paired interval and the exact McNemar p
//!   study_gains.csv   per variant, planner and modality: the distribution over the scenarios of the
//!                     mean-over-τ gain (mean, quartiles, min, max) and the oracle's headroom
//!   study_claims.csv  per variant and paper claim: how many scenario × τ support it, contradict it
//!                     or leave it undecided under a paired test (paper_claims.hpp)
//!   study.md          the same for people, with what the study was made from

#include "hazsim/io/table.hpp"
#include "hazsim/study/family.hpp"
#include "hazsim/study/study.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace hazsim {

//! The distribution of a modality's mean-over-τ gain across the scenarios of one variant.
struct GainDistribution {
  std::string variant, planner, modality;
  std::size_t scenarios = 0;
  double mean = 0, q1 = 0, median = 0, q3 = 0, min = 0, max = 0;
  double oracle_headroom = 0; //!< the mean over the same scenarios of the oracle's mean gain (0 without it)
};

//! The q-quantile (0..1) of `values` by linear interpolation between order statistics (numpy's default).
double quantile(std::vector<double> values, double q);

//! Per variant, planner and modality (first-seen order), over the outcomes of the members.
std::vector<GainDistribution> gain_distributions(const StudyOutcome& outcome);

//! The gains as a table (io/table.hpp): study_gains.csv's columns, and for people the mean gain,
//! its quartiles and maximum in points and the share of the oracle's headroom.
ExportTable study_gains_table(const std::vector<const GainDistribution*>& gains);

//! Writes the four files into `directory` (each atomically) and sets their paths in `outcome`.
void write_study_report(const FamilySpec& family, StudyOutcome& outcome, const std::filesystem::path& directory);

} // namespace hazsim
