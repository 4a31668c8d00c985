#pragma once
//! \file experiment_loader.hpp
//! Loading everything a sweep or a replay needs: the scenario, the dataset and — only when a
//! modality needs them — the language and vision caches, through Dataset::load,
//! LanguageCache::load and VisionCache::load.

#include "hazsim/data/dataset.hpp"
#include "hazsim/scenario/experiment.hpp"
#include "hazsim/language/language_cache.hpp"
#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/vision/vision_cache.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace hazsim {

//! Input files; empty strings select the defaults of paths.hpp.
struct ExperimentFiles {
  std::string dataset;
  std::string language_cache;
  std::string vision_cache;
  std::string tempering; //!< the exponents of VLt-k (fusion_tempering.h5)
};

//! An experiment and the data it points into (kept together; not movable).
struct LoadedExperiment {
  Dataset dataset;
  std::optional<LanguageCache> language;
  std::optional<VisionCache> vision;
  std::optional<FusionTempering> tempering;
  std::optional<Experiment> experiment;
};

//! What a command's options replace in a scenario, before the experiment (and so its inputs key)
//! is made.
struct ScenarioOverrides {
  std::uint64_t runs = 0;               //!< > 0: the run count
  // Initialised explicitly, so that a designated initializer may leave them out (GCC 12 warns otherwise).
  std::optional<RecordsMode> records = std::nullopt;   //!< the key `records`
  std::optional<double> precision = std::nullopt;      //!< the key `precision`
  std::optional<std::uint64_t> max_runs = std::nullopt; //!< the key `max_runs` (with a precision target)
  std::optional<std::string> baseline = std::nullopt;  //!< the key `baseline` ("" for none; checked, scenario/baseline.hpp)
  std::optional<std::vector<std::string>> comparisons = std::nullopt; //!< the key `compare` (scenario/comparisons.hpp)
};

//! Loads and resolves a scenario file with `overrides` applied.
std::unique_ptr<LoadedExperiment> load_experiment(const std::filesystem::path& scenario_file,
                                                  const ExperimentFiles& files, const PlannerRegistry& registry,
                                                  const ScenarioOverrides& overrides = {});

//! The same for a scenario already read (hazsim's Python module reads scenarios with overrides;
//! a session may read a sweep's recorded scenario).
std::unique_ptr<LoadedExperiment> load_experiment(Scenario scenario, const ExperimentFiles& files,
                                                  const ScenarioOverrides& overrides = {});

} // namespace hazsim
