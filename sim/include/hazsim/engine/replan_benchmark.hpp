#pragma once
//! \file replan_benchmark.hpp
//! `hazsim bench replan`: the risk-aware planner's from-scratch search against its incremental one
//! on the same replans. The replans are recorded from real missions (every risk-aware cell of an
//! experiment, runs 0 … n − 1), then posed again, in order, to one planner of each kind; the two
//! must answer alike on every call (the agreement, which must be 1), and their times per call are
//! compared: CPU time of the benchmark's thread, the median over rounds, each ratio paired within
//! a round (a round replays the same calls to every search, one after the other). A yardstick
//! planner may be given as well (the benchmark's own lazy D* Lite, bench/replan_limit/): it
//! answers the same calls and must agree on every one; its time is the limit.

#include "hazsim/planners/planner_registry.hpp"
#include "hazsim/planners/replan_recording.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hazsim {

class Experiment;

//! Records the planner calls of runs 0 … runs − 1 of every cell whose planner is `risk-aware`,
//! cell by cell, with each cell's own planner (its parameters as the scenario gives them).
ReplanRecording record_risk_aware_replans(const Experiment& experiment, const PlannerRegistry& registry,
                                          std::uint64_t runs);

//! What the comparison measured. Times are CPU nanoseconds per call, medians over the rounds.
struct ReplanComparison {
  int rounds = 0;
  std::size_t replans = 0;       //!< calls recorded
  std::size_t missions = 0;
  std::size_t compared = 0;      //!< calls posed to both searches (the first `full_limit`)
  std::size_t new_beliefs = 0;   //!< compared calls that start a mission or see a new belief revision
  double full_ns = 0;            //!< per call, from-scratch search (over the compared calls)
  //! Per call, the incremental search as a sweep runs it once its first runs are done: every τ's
  //! first search made and checkpointed (shared by the runs of a cell), each mission rolling back
  //! to it (over the compared calls, posed to a planner that has answered every recorded call).
  double incremental_ns = 0;
  double ratio = 0;              //!< full_ns / incremental_ns
  //! The same calls posed to a fresh incremental planner: its first search of each τ among them.
  double incremental_cold_ns = 0;
  double ratio_cold = 0;         //!< full_ns / incremental_cold_ns
  //! A fresh incremental planner over every recorded call (its first searches spread over all of
  //! them); the full search costs a whole search per call, so full_ns stands for it there.
  double incremental_all_ns = 0;
  double ratio_all = 0;          //!< full_ns / incremental_all_ns
  double first_search_ns = 0;    //!< a fresh incremental planner's first call: its first search
  //! Per call, posing it without any search (a planner that answers as recorded): the part of
  //! full_ns and incremental_ns that is the replay itself (building the query, its random stream).
  double overhead_ns = 0;
  //! Share of compared calls where the full, the cold and the warm incremental search all answered alike.
  double agreement = 0;
  double recorded_agreement = 0; //!< share of all calls where the incremental search answered as recorded
  double touched_mean = 0;       //!< vertices the incremental search re-settled per call (compared calls)
  //! The yardstick on the same calls as incremental_ns (warm as it is: it has answered every call
  //! once); 0 when there is none. ratio_limit = incremental_ns / limit_ns, paired per round.
  double limit_ns = 0;
  double ratio_limit = 0;
  double limit_agreement = 0;    //!< share of compared calls where it answered as the full search
  //! A mission's start (begin_mission and its first call: the roll-back and the new beliefs), per
  //! start among the compared calls, for the warm incremental search and for the yardstick.
  double start_ns = 0;
  double start_limit_ns = 0;
  std::size_t starts = 0;
};

//! How the comparison runs.
struct ReplanBenchSettings {
  std::size_t full_limit = 0;    //!< calls posed in each round (the full search costs a whole search each)
  int rounds = 5;
  Planner* limit = nullptr;      //!< the yardstick, if any
};

//! Replays `recording` with `risk-aware` planners made from `parameters` (epsilon and the like)
//! with `search` set to "full" and to "incremental". The full search replays only the first
//! `full_limit` calls (on a large map it costs a whole search per call).
ReplanComparison compare_replan_searches(const ReplanRecording& recording, const Graph& graph,
                                         const PlannerRegistry& registry, PlannerParameters parameters,
                                         std::uint64_t seed, const ReplanBenchSettings& settings);

} // namespace hazsim

namespace hazsim {

//! The missions a replan benchmark records on a map that has no scenario of its own.
struct ReplanScenarioSpec {
  std::string map_toml;         //!< the `[map]` section (with its sub-tables) naming the map
  std::string start_toml;       //!< e.g. "start = [15, 21]"; empty: the vertex farthest from every exit
  std::vector<std::string> modalities = {"vision"}; //!< of the risk-aware planner
  std::uint64_t runs = 50;
  std::vector<int> taus = {2, 3};
};

//! A scenario for `spec` on `graph` (the map the section names, as loaded): every tenth vertex
//! (index ≡ 1 mod 10) shows a burning room, the others an intact interior, so that beliefs change as
//! the team observes and the safest path bends; one risk-aware planner with spec's modalities.
std::string replan_scenario_toml(const Graph& graph, const ReplanScenarioSpec& spec);

} // namespace hazsim
