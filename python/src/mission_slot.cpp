#include "mission_slot.hpp"

#include "views.hpp"

#include <algorithm>
#include <cstring>

namespace hazsim::python {

void MissionSlot::start(const Experiment& experiment, std::size_t cell, std::uint64_t run) {
  query_ = nullptr;
  stepper_.reset(); // it points into world_ and workspace_, which the new run overwrites
  run_ = run;
  sample_world(experiment, run, world_);
  stepper_ = std::make_unique<MissionStepper>(experiment, cell, world_, workspace_);
  query_ = stepper_->next_decision();
}

std::vector<VertexIndex> MissionSlot::actions() const {
  if (!query_) {
    return {};
  }
  const Graph& graph = query_->graph;
  std::vector<VertexIndex> actions;
  for (VertexIndex w : sorted_neighbours(graph, query_->current, true)) {
    const bool vertex_closed = !query_->closed.empty() && query_->closed[w] != 0;
    const bool arc_closed = !query_->closed_arcs.empty() && query_->closed_arcs[*graph.find_arc(query_->current, w)] != 0;
    if (!vertex_closed && !arc_closed) {
      actions.push_back(w);
    }
  }
  return actions;
}

void MissionSlot::write_action_mask(std::int8_t* mask) const {
  std::fill_n(mask, workspace_.survival.size(), std::int8_t{0});
  for (VertexIndex w : actions()) {
    mask[w] = 1;
  }
}

void MissionSlot::choose(VertexIndex next) {
  stepper_->choose(next);
  query_ = stepper_->next_decision();
}

void MissionSlot::write_observation(const ObservationBuffers& out) const {
  const std::size_t vertices = workspace_.survival.size();
  *out.current = stepper_->current();
  *out.step = static_cast<std::int64_t>(stepper_->record().steps);
  std::memcpy(out.beliefs, workspace_.belief.data(), vertices * sizeof(DangerPmf));
  std::memcpy(out.survival, workspace_.survival.data(), vertices * sizeof(double));
  for (std::size_t v = 0; v < vertices; ++v) {
    out.observed[v] = workspace_.observed[v] != 0 ? 1 : 0;
  }
  std::fill_n(out.just_observed, vertices, std::int8_t{0});
  for (VertexIndex v : stepper_->last_observed()) {
    out.just_observed[v] = 1;
  }
}

} // namespace hazsim::python
