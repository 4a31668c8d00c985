#include "hazsim/planners/replan_recording.hpp"

#include "hazsim/core/resource_usage.hpp"
#include "hazsim/core/rng.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace hazsim {

ReplanRecording::ReplanRecording(std::size_t vertex_count, std::span<const VertexIndex> exits)
    : exits_(exits.begin(), exits.end()),
      last_survival_(vertex_count, std::numeric_limits<double>::quiet_NaN()), last_belief_(vertex_count) {}

void ReplanRecording::record(const PlanningQuery& query, VertexIndex answer, bool starts_mission,
                             VertexIndex mission_start) {
  if (query.survival.size() != last_survival_.size() || query.beliefs.size() != last_belief_.size()) {
    throw std::invalid_argument("replan recording: a query on a map of another size");
  }
  // A survival that compares unequal (NaN before the first call) or a belief that differs is a
  // change; both are kept, since a planner may read either.
  for (std::size_t v = 0; v < last_survival_.size(); ++v) {
    if (!(query.survival[v] == last_survival_[v]) || query.beliefs[v] != last_belief_[v]) {
      last_survival_[v] = query.survival[v];
      last_belief_[v] = query.beliefs[v];
      changes_.push_back({static_cast<VertexIndex>(v), query.survival[v], query.beliefs[v]});
    }
  }
  RecordedCall call;
  call.starts_mission = starts_mission;
  call.mission_start = mission_start;
  call.tau = query.tau;
  call.current = query.current;
  call.step = query.step;
  call.belief_revision = query.belief_revision;
  call.random_key = calls_.size();
  call.changes_end = changes_.size();
  call.answer = answer;
  if (starts_mission) {
    call.start_survival = query.start_survival;
    call.set_begin = set_since_start_.size();
    set_since_start_.insert(set_since_start_.end(), query.set_since_start.begin(), query.set_since_start.end());
    call.set_end = set_since_start_.size();
  }
  calls_.push_back(call);
  missions_ += starts_mission ? 1 : 0;
}

void RecordingPlanner::begin_mission(const MissionStart& start) {
  inner_.begin_mission(start);
  starts_mission_ = true;
  mission_start_ = start.start;
}

VertexIndex RecordingPlanner::next_vertex(const PlanningQuery& query) {
  const VertexIndex answer = inner_.next_vertex(query);
  recording_.record(query, answer, starts_mission_, mission_start_);
  starts_mission_ = false;
  return answer;
}

namespace {
// What reading the thread clock twice costs (a system call each): the median of many pairs.
double clock_pair_seconds() {
  std::vector<double> pairs(201);
  for (double& pair : pairs) {
    const double begun = thread_cpu_seconds();
    pair = thread_cpu_seconds() - begun;
  }
  std::nth_element(pairs.begin(), pairs.begin() + 100, pairs.end());
  return pairs[100];
}
} // namespace

ReplayOutcome replay_calls(const ReplanRecording& recording, const Graph& graph, Planner& planner, std::uint64_t seed,
                           std::size_t limit) {
  if (graph.vertex_count() != recording.vertex_count()) {
    throw std::invalid_argument("replan replay: the graph is not the recorded map");
  }
  const auto& calls = recording.calls();
  const auto& changes = recording.changes();
  const std::size_t count = std::min(limit, calls.size());
  std::vector<double> survival(recording.vertex_count(), 0.0);
  std::vector<DangerPmf> belief(recording.vertex_count());
  ReplayOutcome outcome;
  outcome.answers.reserve(count);
  std::vector<VertexIndex> changed;
  std::size_t applied = 0;
  const double clock_pair = clock_pair_seconds();
  const double began = thread_cpu_seconds();
  for (std::size_t i = 0; i < count; ++i) {
    const RecordedCall& call = calls[i];
    changed.clear();
    for (; applied < call.changes_end; ++applied) {
      survival[changes[applied].vertex] = changes[applied].survival;
      belief[changes[applied].vertex] = changes[applied].belief;
      changed.push_back(changes[applied].vertex);
    }
    const double start_began = call.starts_mission ? thread_cpu_seconds() : 0;
    if (call.starts_mission) {
      planner.begin_mission(MissionStart{graph, call.mission_start, call.tau, recording.exits()});
    }
    RandomStream random(seed, RandomPurpose::planner, call.random_key);
    // What changed since the previous call is what changed since the mission's previous query,
    // except at a mission's first, where everything counts as changed (as in a mission).
    PlanningQuery query{graph, call.current, belief, survival, call.belief_revision, call.tau,
                        recording.exits(), call.step, random, changed, call.starts_mission};
    if (call.starts_mission) { // what the mission's first query said of its start
      query.start_survival = call.start_survival;
      query.set_since_start =
          std::span(recording.set_since_start()).subspan(call.set_begin, call.set_end - call.set_begin);
    }
    outcome.answers.push_back(planner.next_vertex(query));
    if (call.starts_mission) {
      outcome.start_seconds += std::max(0.0, thread_cpu_seconds() - start_began - clock_pair);
      ++outcome.starts;
    }
  }
  // The starts' clock reads are part of the loop's time, not of the replay: take them out.
  outcome.seconds = std::max(0.0, thread_cpu_seconds() - began - static_cast<double>(outcome.starts) * clock_pair);
  return outcome;
}

} // namespace hazsim
