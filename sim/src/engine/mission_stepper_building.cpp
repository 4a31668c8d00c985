// MissionStepper's response to the building changing under the team (docs/semantics.md §3.7–3.8):
// the hazard's level changes, closures, and the team finding a way shut. The rest of the stepper is
// in mission_stepper.cpp.
#include "hazsim/engine/mission_stepper.hpp"

#include "hazsim/engine/world.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <array>
#include <string>

namespace hazsim {

std::uint32_t MissionStepper::shown(VertexIndex v) const {
  return dynamic_hazard_ ? work_.image[v] : world_.image(v);
}

void MissionStepper::note_changed(VertexIndex v) {
  if (!dynamic_hazard_) { // each vertex is observed once, so listed once
    work_.changed.push_back(v);
  } else if (!work_.listed[v]) {
    work_.listed[v] = 1;
    work_.changed.push_back(v);
  }
}

// The vertex the team walked to closed while it walked: it walks back along the reverse arc (the
// link it came by, which it is on) and enters the vertex it came from again. With no way back, or
// that vertex closed too, the team is trapped between the two.
void MissionStepper::turn_back(const Event& event) {
  const Arc& arc = graph_.arc(event.arc);
  closures_.find_shut(event.arc);
  const std::optional<ArcIndex> back = graph_.find_arc(arc.target, arc.source);
  if (returning_ || !back || closures_.vertex_closed(arc.source)) {
    log(event, trace_ ? fmt::format("finds {} closed and cannot go back", graph_.vertex(arc.target).id) : "");
    work_.events.schedule(event.time, EventKind::trapped, arc.source);
    return;
  }
  log(event, trace_ ? fmt::format("finds {} closed; turns back to {}", graph_.vertex(arc.target).id,
                                  graph_.vertex(arc.source).id)
                    : "");
  returning_ = true;
  ++record_.steps;
  work_.events.schedule(event.time + graph_.arc_time(*back, experiment_.scenario().speed), EventKind::arrive,
                        arc.source, *back);
}

void MissionStepper::change_hazard(const Event& event) {
  const bool knows_map = cell_.modality.knows_map();
  std::array<std::string, kDangerLevels> now_at; // for the trace: the vertices now at each level
  for (const HazardChange& change : world_.hazard.group(event.group)) {
    const VertexIndex v = change.vertex;
    work_.image[v] = change.image;
    work_.version[v] = change.version;
    if (knows_map) { // a modality that knows the map knows it as it is now
      work_.seen_version[v] = change.version;
      const double survival_before = work_.survival[v];
      set_belief(v, model_.initial_belief(cell_.modality, change.image));
      ++belief_revision_;
      if (work_.survival[v] != survival_before) {
        note_changed(v);
      }
    }
    if (trace_) {
      now_at[change.level - 1] += " " + graph_.vertex(v).id;
    }
  }
  if (trace_) { // "now level 3: 37 44; level 5: 53"
    std::string detail;
    for (int level = 1; level <= kDangerLevels; ++level) {
      if (!now_at[level - 1].empty()) {
        detail += fmt::format("{}level {}:{}", detail.empty() ? "now " : "; ", level, now_at[level - 1]);
      }
    }
    log(event, detail);
  }
  if (event.group + 1 < world_.hazard.groups()) {
    work_.events.schedule_hazard(world_.hazard.group_time(event.group + 1), event.group + 1);
  }
}

void MissionStepper::apply_closure(const Event& event) {
  const bool learnt = closures_.close(event.group);
  log(event, trace_ ? fmt::format("{} closes{}",
                                  experiment_.scenario().hazard.closures[world_.hazard.closures[event.group].closure].name,
                                  learnt ? "; the team knows" : "")
                    : "");
  if (event.group + 1 < world_.hazard.closures.size()) {
    work_.events.schedule_closure(world_.hazard.closures[event.group + 1].time, event.group + 1);
  }
}

} // namespace hazsim
