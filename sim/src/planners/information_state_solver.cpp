#include "hazsim/planners/information_state_solver.hpp"

#include "hazsim/map/hop_distances.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <numeric>

namespace hazsim {
namespace {

// The probability of observing outcome `id` of an image of class c.
double outcome_probability(const ImageClass& c, std::uint16_t id) {
  for (const auto& [outcome, p] : c.outcomes) {
    if (outcome == id) {
      return p;
    }
  }
  return 0;
}

// Values closer than this are one value that rounding split (products taken in another order).
constexpr double kSameValue = 1e-12;

} // namespace

std::size_t best_candidate(std::span<const CandidateValue> candidates) {
  double best = -1;
  for (const CandidateValue& c : candidates) {
    if (c.survive > 0) {
      best = std::max(best, c.value);
    }
  }
  std::size_t chosen = candidates.size();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const CandidateValue& c = candidates[i];
    if (c.survive > 0 && c.value >= best - kSameValue && (chosen == candidates.size() || c.arcs < candidates[chosen].arcs)) {
      chosen = i;
    }
  }
  return chosen;
}

InformationStateSolver::InformationStateSolver(const InformationModel& model, std::uint64_t max_states)
    : model_(model), graph_(model.graph()), max_states_(max_states), knowledge_(graph_.vertex_count()) {
  const std::size_t n = graph_.vertex_count();
  const std::uint32_t range = model.settings().sensing_range;
  to_exit_.assign(n, kFarAway);
  for (VertexIndex v = 0; v < n; ++v) {
    hops_.push_back(hop_distances(graph_, v, kFarAway - 1, false));
    auto& seen = range_.emplace_back();
    for (VertexIndex w = 0; w < n; ++w) {
      if (w != v && hops_[v][w] <= range) {
        seen.push_back(w);
      }
    }
  }
  for (VertexIndex v = 0; v < n; ++v) {
    for (const VertexIndex exit : graph_.exits()) {
      to_exit_[v] = std::min(to_exit_[v], hops_[v][exit]);
    }
  }
}

// The weight of class c given what is known of its vertex: its images, times the probability of
// the outcome observed, times the likelihood of the entries survived so far.
double InformationStateSolver::weight(const ImageClass& c, const VertexKnowledge& k) const {
  double w = c.count;
  if (k.observed != 0) {
    w *= outcome_probability(c, static_cast<std::uint16_t>(k.observed - 1));
  }
  for (int entry = 0; entry < k.survived; ++entry) {
    w *= c.survival;
  }
  return w;
}

double InformationStateSolver::survive_entering(VertexIndex v) const {
  const VertexKnowledge& k = knowledge_[v];
  if (model_.settings().danger_drawn_once && k.survived > 0) {
    return 1.0; // the one draw of this run was survived before
  }
  double total = 0, survive = 0;
  for (const ImageClass& c : model_.pool_of(v).classes) {
    const double w = weight(c, k);
    total += w;
    survive += w * c.survival;
  }
  return total > 0 ? survive / total : 0.0;
}

// Whether some walk from `at` may still enter w and then reach an exit within the step cap: if
// not, nothing about w can change the value, now or later (the bound only shrinks as arcs pass).
bool InformationStateSolver::relevant(VertexIndex w, VertexIndex at, std::uint64_t steps) const {
  const std::uint64_t left = model_.settings().step_cap - steps;
  return hops_[at][w] != kFarAway && to_exit_[w] != kFarAway &&
         static_cast<std::uint64_t>(hops_[at][w]) + to_exit_[w] <= left;
}

double InformationStateSolver::value_from(VertexIndex start) {
  if (graph_.is_exit(start)) {
    return 1.0;
  }
  std::fill(knowledge_.begin(), knowledge_.end(), VertexKnowledge{});
  if (model_.settings().knows_map) { // every vertex is known from the start
    std::vector<VertexIndex> all(graph_.vertex_count());
    std::iota(all.begin(), all.end(), VertexIndex{0});
    return observe(all, 0, start, 0).success;
  }
  return arrive(start, 0).success;
}

InformationStateSolver::Value InformationStateSolver::arrive(VertexIndex v, std::uint64_t steps) {
  std::vector<VertexIndex> fresh;
  for (const VertexIndex w : range_[v]) {
    // What an uninformative pool or an irrelevant vertex shows changes nothing: not branched on.
    if (knowledge_[w].observed == 0 && !model_.pool_of(w).uninformative() && relevant(w, v, steps)) {
      fresh.push_back(w);
    }
  }
  return observe(fresh, 0, v, steps);
}

// The expectation over what observing fresh[i…] shows (independent vertices, one at a time).
InformationStateSolver::Value InformationStateSolver::observe(const std::vector<VertexIndex>& fresh, std::size_t i,
                                                              VertexIndex at, std::uint64_t steps) {
  if (i == fresh.size()) {
    return decide(at, steps);
  }
  const VertexIndex w = fresh[i];
  if (model_.pool_of(w).uninformative() || !relevant(w, at, steps)) {
    return observe(fresh, i + 1, at, steps);
  }
  std::map<std::uint16_t, double> shown; // P(outcome), given the entries survived at w so far
  double total = 0;
  for (const ImageClass& c : model_.pool_of(w).classes) {
    const double p = weight(c, knowledge_[w]);
    for (const auto& [outcome, q] : c.outcomes) {
      shown[outcome] += p * q;
    }
    total += p;
  }
  Value value;
  for (const auto& [outcome, p] : shown) {
    if (p == 0) {
      continue;
    }
    knowledge_[w].observed = static_cast<std::uint16_t>(outcome + 1);
    const Value after = observe(fresh, i + 1, at, steps);
    value.success += p / total * after.success;
    value.arcs += p / total * after.arcs;
  }
  knowledge_[w].observed = 0;
  return value;
}

// An entry count matters only while it can still move the posterior: not at all when every
// class still possible survives alike, and only whether it is 0 when the others are deadly.
std::uint8_t InformationStateSolver::survived_key(VertexIndex w) const {
  const VertexKnowledge& k = knowledge_[w];
  if (model_.settings().danger_drawn_once || k.survived == 0) {
    return k.survived;
  }
  double any = -1, living = -1;
  bool one_value = true, one_living = true;
  for (const ImageClass& c : model_.pool_of(w).classes) {
    if (weight(c, VertexKnowledge{k.observed, 0}) == 0) {
      continue;
    }
    one_value = one_value && (any < 0 || c.survival == any);
    any = c.survival;
    if (c.survival > 0) {
      one_living = one_living && (living < 0 || c.survival == living);
      living = c.survival;
    }
  }
  return one_value ? 0 : one_living ? 1 : k.survived;
}

std::string InformationStateSolver::key(VertexIndex at, std::uint64_t steps) const {
  std::string packed(sizeof(VertexIndex) + sizeof(std::uint32_t) + 3 * knowledge_.size(), '\0');
  const auto step_count = static_cast<std::uint32_t>(steps);
  std::memcpy(packed.data(), &at, sizeof at);
  std::memcpy(packed.data() + sizeof at, &step_count, sizeof step_count);
  std::size_t offset = sizeof at + sizeof step_count;
  for (VertexIndex w = 0; w < knowledge_.size(); ++w, offset += 3) {
    if (!relevant(w, at, steps)) {
      continue; // left as zeros: what is known of w cannot matter any more
    }
    std::memcpy(packed.data() + offset, &knowledge_[w].observed, sizeof knowledge_[w].observed);
    packed[offset + 2] = static_cast<char>(survived_key(w));
  }
  return packed;
}

InformationStateSolver::Value InformationStateSolver::value_after_entering(VertexIndex w, std::uint64_t steps) {
  if (graph_.is_exit(w)) {
    return Value{1.0, 0.0};
  }
  const VertexKnowledge before = knowledge_[w];
  if (before.survived == UINT8_MAX) {
    throw SolverLimitError("a vertex entered more than 255 times: lower the step cap");
  }
  knowledge_[w].survived = model_.settings().danger_drawn_once ? 1 : static_cast<std::uint8_t>(before.survived + 1);
  const Value after = arrive(w, steps + 1);
  knowledge_[w] = before;
  return after;
}

// Entering w from a state after `steps` arcs: survive it, then go on optimally (one arc, and the
// arcs after it if the team lives).
CandidateValue InformationStateSolver::candidate(VertexIndex w, std::uint64_t steps) {
  CandidateValue c{w, survive_entering(w), 0, 1};
  if (c.survive > 0) {
    const Value after = value_after_entering(w, steps);
    c.value = c.survive * after.success;
    c.arcs = 1 + c.survive * after.arcs;
  }
  return c;
}

// The team at `at` after `steps` arcs chooses the next vertex; 0 at the step cap or with no way on.
// A candidate whose survival is below the best value found cannot win (its value is at most its
// survival), so it is not explored: the maximum, hence the memo, stays exact.
InformationStateSolver::Value InformationStateSolver::decide(VertexIndex at, std::uint64_t steps) {
  if (steps >= model_.settings().step_cap) {
    return Value{};
  }
  std::string state = key(at, steps);
  if (const auto found = memo_.find(state); found != memo_.end()) {
    return found->second;
  }
  if (memo_.size() >= max_states_) {
    throw SolverLimitError(fmt::format("more than {} information states (--max-states): the map, the step cap "
                                       "or the modality's observations are too many to solve exactly",
                                       max_states_));
  }
  std::vector<std::pair<double, VertexIndex>> ways;
  for (const ArcIndex a : graph_.out_arcs(at)) {
    const VertexIndex w = graph_.arc(a).target;
    ways.emplace_back(survive_entering(w), w);
  }
  // Likeliest first, out-arc order among equals (a stable sort): best_candidate's order.
  std::stable_sort(ways.begin(), ways.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<CandidateValue> explored;
  double best = 0;
  for (const auto& [survive, w] : ways) {
    if (survive == 0 || survive < best - kSameValue) {
      break;
    }
    explored.push_back(candidate(w, steps));
    best = std::max(best, explored.back().value);
  }
  const std::size_t chosen = best_candidate(explored);
  const Value value = chosen == explored.size() ? Value{} : Value{explored[chosen].value, explored[chosen].arcs};
  memo_.emplace(std::move(state), value);
  return value;
}

std::vector<CandidateValue> InformationStateSolver::candidates(VertexIndex at, std::uint64_t steps,
                                                               std::span<const VertexKnowledge> knowledge) {
  if (knowledge.size() != knowledge_.size()) {
    throw std::invalid_argument("InformationStateSolver::candidates: one knowledge per vertex");
  }
  std::copy(knowledge.begin(), knowledge.end(), knowledge_.begin());
  std::vector<CandidateValue> found;
  for (const ArcIndex a : graph_.out_arcs(at)) {
    const VertexIndex w = graph_.arc(a).target;
    found.push_back(steps < model_.settings().step_cap ? candidate(w, steps) : CandidateValue{w, 0, 0, 1});
  }
  return found;
}

} // namespace hazsim
