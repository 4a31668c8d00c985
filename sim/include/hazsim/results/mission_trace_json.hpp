#pragma once
//! \file mission_trace_json.hpp
//! One replayed mission as JSON (`hazsim run … --json`): the map, the run's world (each vertex's
//! image, scene, true PMF and survival at τ), the mission's record, path and events, and at every
//! planner call the beliefs, estimates ŝ and observed flags of all vertices, the arc chosen, the
//! danger drawn on entering its vertex and what was observed there (and the same of the entry after
//! the last call) — everything analysis/plot_map.py and animate_mission.py draw, without parsing
//! the events' text. The layout is documented in docs/data-formats.md.

#include "hazsim/engine/mission.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hazsim {

//! The JSON document of run `run` of `cell`, whose replay gave `record` and `trace`.
std::string mission_trace_json(const Experiment& experiment, std::size_t cell, std::uint64_t run,
                               const MissionRecord& record, const std::vector<TraceEntry>& trace);

} // namespace hazsim
