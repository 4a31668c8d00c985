#pragma once
//! \file recorded_scenario.hpp
//! The scenario a sweep ran, read back from its results.h5 (`@scenario_text`, read as if it lay at
//! `@scenario_file`, whose directory its relative paths start from): so `hazsim run RESULTS.h5 …`
//! replays exactly what was swept — the Python module's overrides included — even when the
//! scenario file says something else now or is gone.

#include "hazsim/scenario/scenario_source.hpp"

#include <filesystem>
#include <optional>

namespace hazsim {

//! Whether `path` names a sweep's results: a results.h5, or a directory holding one.
bool names_results(const std::filesystem::path& path);

//! The recorded scenario of the results `path` names (InputError for a file that is not
//! hazsim's results at this layout version).
ScenarioSource recorded_scenario_source(const std::filesystem::path& path);

} // namespace hazsim
