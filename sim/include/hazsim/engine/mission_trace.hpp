#pragma once
//! \file mission_trace.hpp
//! What a traced mission keeps of each of its events (`hazsim run --trace` and `--json`): the
//! readable detail, and the structured data behind it — on `observe` the vertices observed for
//! the first time with what was sensed and the belief it gave, on `survival_check` the danger
//! drawn, and on every planner call the whole belief the planner saw and the arc it chose. All of
//! it is filled only when a trace is recorded: the sweep passes none and pays nothing.

#include "hazsim/core/danger.hpp"
#include "hazsim/engine/event_queue.hpp"
#include "hazsim/planners/planner.hpp"
#include "hazsim/sensing/observation_detail.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hazsim {

//! A vertex observed for the first time, and the belief the observation left.
struct TraceObservation {
  VertexIndex vertex = kNoVertex;
  ObservationDetail sensed; //!< y_V and the words heard; empty without a sensor
  DangerPmf belief{};       //!< the belief after it (the prior's under no-sensor)
  double survival = 0;      //!< ŝ of that belief at the cell's τ
};

//! The danger drawn on entering a vertex.
struct TraceDangerDraw {
  int level = 0;             //!< D, 1..5
  std::uint32_t visit = 0;   //!< 0 on the first entry into the vertex, 1 on the second, …
  bool survived = false;     //!< D ≤ τ
  std::uint32_t image = 0;   //!< the vertex's pool image (ObservationModel::image)
};

//! What the team believed when the planner chose, and what it chose: a trace keeps one per planner
//! call so that a plot can show the beliefs behind each choice (they change as the team observes).
struct TraceDecision {
  std::uint32_t step = 0;             //!< arcs walked before this choice
  VertexIndex chosen = kNoVertex;     //!< the planner's answer; kNoVertex when it saw no way to an exit
  std::vector<double> survival;       //!< ŝ_j of every vertex at that moment, in vertex order
  std::vector<std::uint8_t> observed; //!< 1 for every vertex observed by then, in vertex order
  //! The planner's reasons (Planner::explain), when it gives them.
  std::optional<DecisionExplanation> explanation;
  std::vector<DangerPmf> beliefs;     //!< the belief b_j of every vertex at that moment, in vertex order
  std::optional<ArcIndex> arc;        //!< the arc to `chosen`; none when the team is stranded
};

//! One line of a mission's event trace.
struct TraceEntry {
  Event event;
  std::string detail;
  //! On a replan that called the planner: the beliefs it saw and its answer; empty on other events.
  std::optional<TraceDecision> decision;
  //! On observe: the vertices observed for the first time, in the order observed.
  std::vector<TraceObservation> observations;
  //! On survival_check: the danger drawn.
  std::optional<TraceDangerDraw> danger;
};

} // namespace hazsim
