#pragma once
// The options of every command that fuses the two perception caches (perceive fusion, tempering
// and reliability): the model's prior and likelihood floor, and the files it reads. Declared once so
// that the three commands spell, document and check them alike.

#include "hazsim/fusion/prior.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace hazsim::cli {

struct FusionInputOptions {
  std::string prior = "uniform";
  double floor = 0;     //!< set from FusionSettings' default by add_fusion_input_options
  std::string vision;   //!< empty: <results>/perception/vision_cache.h5
  std::string language; //!< empty: <results>/perception/language_cache.h5
  std::string dataset;  //!< empty: dataset.h5 in the cache
};

//! Whether `--prior test-mean` (the test images' mean vote PMF) makes sense for the command.
enum class TestMeanPrior { refused, allowed };

//! Adds --prior, --floor, --vision, --language and --dataset to `command`; `prior_help` says what
//! the paper's prior is to this command's readers.
void add_fusion_input_options(CLI::App& command, FusionInputOptions& options, TestMeanPrior test_mean,
                              const std::string& prior_help);

//! The --prior of `options`; a UsageError naming the choices for anything else.
PriorSpec fusion_prior(const FusionInputOptions& options, TestMeanPrior test_mean);

} // namespace hazsim::cli
