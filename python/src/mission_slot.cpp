#include "mission_slot.hpp"

#include "views.hpp"

#include <algorithm>
#include <cstring>

namespace hazsim::python {
namespace {

// `shape` with the batch's leading axis, when there is one.
std::vector<py::ssize_t> batched(std::optional<std::size_t> batch, std::initializer_list<std::size_t> shape) {
  std::vector<py::ssize_t> dimensions;
  if (batch) {
    dimensions.push_back(static_cast<py::ssize_t>(*batch));
  }
  for (std::size_t extent : shape) {
    dimensions.push_back(static_cast<py::ssize_t>(extent));
  }
  return dimensions;
}

} // namespace

ObservationArrays::ObservationArrays(std::size_t vertices, std::optional<std::size_t> batch)
    : vertices_(vertices), current_(batched(batch, {})), step_(batched(batch, {})),
      beliefs_(batched(batch, {vertices, kDangerLevels})), survival_(batched(batch, {vertices})),
      observed_(batched(batch, {vertices})), just_observed_(batched(batch, {vertices})) {}

ObservationBuffers ObservationArrays::mission(std::size_t i) {
  return {current_.mutable_data() + i, step_.mutable_data() + i, beliefs_.mutable_data() + i * vertices_ * kDangerLevels,
          survival_.mutable_data() + i * vertices_, observed_.mutable_data() + i * vertices_,
          just_observed_.mutable_data() + i * vertices_};
}

py::dict ObservationArrays::dict() const {
  return py::dict(py::arg("current") = current_, py::arg("step") = step_, py::arg("beliefs") = beliefs_,
                  py::arg("survival") = survival_, py::arg("observed") = observed_,
                  py::arg("just_observed") = just_observed_);
}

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

bool MissionSlot::allows(std::int64_t action) const {
  if (action == static_cast<std::int64_t>(kNoVertex)) {
    return true;
  }
  const std::vector<VertexIndex> allowed = actions();
  return action >= 0 && std::find(allowed.begin(), allowed.end(), static_cast<VertexIndex>(action)) != allowed.end();
}

void MissionSlot::choose(std::int64_t action) {
  stepper_->choose(static_cast<VertexIndex>(action)); // kNoVertex included: it is a VertexIndex value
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
