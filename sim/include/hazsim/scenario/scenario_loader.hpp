#pragma once
//! \file scenario_loader.hpp
//! Reading a scenario from disk: the file itself, and the map files its `[map]` section names —
//! "@data/…" inside the data directory (paths::locate_data: `$HAZSIM_DATA`, …), other relative
//! paths beside the scenario — each recorded with its SHA-256.

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/scenario/map_source.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <filesystem>

namespace hazsim {

//! The MapResolver that reads map files from disk.
ResolvedMap read_referenced_map(const MapReference& reference);

//! Reads and checks a scenario file (parse_scenario with read_referenced_map).
Scenario load_scenario(const std::filesystem::path& file, const PlannerRegistry& registry);

} // namespace hazsim
