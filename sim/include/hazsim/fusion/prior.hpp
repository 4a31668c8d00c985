#pragma once
//! \file prior.hpp
//! The prior p(d) that fusion starts from and that an unobserved vertex is believed to have:
//!   uniform      every level 1/5 (the paper's)
//!   train+val    the share of each ground-truth level D̃ among the train and validation images —
//!                learnt without the test set, for the fusion table
//!   test-mean    the mean true PMF (normalised votes) over the test images: what a vertex of the
//!                simulated building, whose images are test images, looks like on average
//!   p1..p5       five positive numbers, normalised
//! A prior is named by its text everywhere it is recorded.

#include "hazsim/core/danger.hpp"
#include "hazsim/data/dataset.hpp"

#include <optional>
#include <string>
#include <string_view>

namespace hazsim {

enum class PriorKind { uniform, train_and_val, test_mean, given };

struct PriorSpec {
  PriorKind kind = PriorKind::uniform;
  DangerPmf values{}; //!< for `given`: normalised
  //! "uniform", "train+val", "test-mean" or "[p1, …, p5]" (17 significant digits).
  std::string name() const;
  bool operator==(const PriorSpec&) const = default;
};

//! "uniform", "train+val", "test-mean"; nullopt for anything else.
std::optional<PriorSpec> parse_named_prior(std::string_view text);
//! Five positive finite numbers, normalised; nullopt when they are not.
std::optional<PriorSpec> prior_from_values(const DangerPmf& values);
//! A prior as written on a command line: a name (parse_named_prior) or five positive numbers
//! "p1,…,p5" (normalised); nullopt for anything else.
std::optional<PriorSpec> parse_prior(std::string_view text);

//! The PMF of a prior (the dataset is read for train+val and test-mean).
DangerPmf prior_pmf(const PriorSpec& prior, const Dataset& dataset);

//! The share of each D̃ among the train+val images.
DangerPmf train_and_val_prior(const Dataset& dataset);
//! The mean normalised vote PMF over the test images.
DangerPmf test_mean_prior(const Dataset& dataset);

} // namespace hazsim
