#include "hazsim/planners/information_state_solver.hpp"

#include "hazsim/map/hop_distances.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <map>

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

// Whether observing w (from `at`, after `steps` arcs) would be news: not yet observed, from a pool
// whose outcomes tell survival apart, and still relevant. Anything else changes nothing that
// matters, and is not branched on.
bool InformationStateSolver::news(VertexIndex w, VertexIndex at, std::uint64_t steps) const {
  return knowledge_[w].observed == 0 && !model_.pool_of(w).uninformative() && relevant(w, at, steps);
}

double InformationStateSolver::value_from(VertexIndex start) {
  if (graph_.is_exit(start)) {
    return 1.0;
  }
  std::fill(knowledge_.begin(), knowledge_.end(), VertexKnowledge{});
  if (model_.settings().knows_map) { // every vertex is known from the start
    std::vector<VertexIndex> all;
    for (VertexIndex w = 0; w < graph_.vertex_count(); ++w) {
      if (news(w, start, 0)) {
        all.push_back(w);
      }
    }
    return observe(all, 0, start, 0).success;
  }
  return arrive(start, 0).success;
}

InformationStateSolver::Value InformationStateSolver::arrive(VertexIndex v, std::uint64_t steps) {
  std::vector<VertexIndex> fresh;
  for (const VertexIndex w : range_[v]) {
    if (news(w, v, steps)) {
      fresh.push_back(w);
    }
  }
  return observe(fresh, 0, v, steps);
}

// The expectation over what observing fresh[i…] shows (independent vertices, one at a time; each
// of them news).
InformationStateSolver::Value InformationStateSolver::observe(const std::vector<VertexIndex>& fresh, std::size_t i,
                                                              VertexIndex at, std::uint64_t steps) {
  if (i == fresh.size()) {
    return decide(at, steps);
  }
  const VertexIndex w = fresh[i];
  // P(what is shown), given the entries survived at w so far, per survival class of outcomes
  // (each stands for its class: only the posterior over survival values matters from now on).
  const PoolModel& pool = model_.pool_of(w);
  std::map<std::uint16_t, std::pair<double, std::uint16_t>> shown; // class → (P, an outcome of it)
  double total = 0;
  for (const ImageClass& c : pool.classes) {
    const double p = weight(c, knowledge_[w]);
    for (const auto& [outcome, q] : c.outcomes) {
      auto& [mass, representative] = shown.try_emplace(pool.survival_class[outcome], 0.0, outcome).first->second;
      mass += p * q;
    }
    total += p;
  }
  Value value;
  for (const auto& [survival_class, shown_as] : shown) {
    const auto& [p, outcome] = shown_as;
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
    // An observed vertex is keyed by the survival class of what it showed (1 + its id).
    const std::uint16_t observed = knowledge_[w].observed;
    const std::uint16_t shown =
        observed == 0 ? 0 : static_cast<std::uint16_t>(1 + model_.pool_of(w).survival_class[observed - 1]);
    std::memcpy(packed.data() + offset, &shown, sizeof shown);
    packed[offset + 2] = static_cast<char>(survived_key(w));
  }
  return packed;
}

InformationStateSolver::Value InformationStateSolver::value_after_entering(VertexIndex w, std::uint64_t steps) {
  if (graph_.is_exit(w)) {
    return Value{1.0, 0.0};
  }
  const VertexKnowledge before = count_entry(w);
  const Value after = arrive(w, steps + 1);
  knowledge_[w] = before;
  return after;
}

// Whether every vertex whose observation could still matter (relevant, informative) is observed:
// then nothing the team learns from here on is news, but for its own survival.
bool InformationStateSolver::nothing_left_to_observe(VertexIndex at, std::uint64_t steps) const {
  for (VertexIndex w = 0; w < graph_.vertex_count(); ++w) {
    if (news(w, at, steps)) {
      return false;
    }
  }
  return true;
}

// The value when nothing is left to observe: the best walk to an exit within the arcs left, each
// entry surviving with its posterior survival now. The optimum is a simple path, so this is exact:
// a walk that re-enters a vertex multiplies in one more factor ≤ 1 (its entries' joint survival
// E[s^(n+m)]/E[s^n] falls with m), and nothing it could observe on the way is news. Backwards
// over the arcs left, as (success, expected arcs) with best_candidate's rule; `best_[v]` is the
// value of standing at v with r arcs left.
InformationStateSolver::Value InformationStateSolver::safest_walk(VertexIndex at, std::uint64_t steps) {
  const std::size_t n = graph_.vertex_count();
  most_.resize(n);
  for (VertexIndex v = 0; v < n; ++v) {
    most_[v] = survive_entering(v);
  }
  const std::uint64_t left = model_.settings().step_cap - steps;
  walk_.assign(n, Value{});
  for (const VertexIndex exit : graph_.exits()) {
    walk_[exit] = Value{1.0, 0.0};
  }
  next_walk_ = walk_;
  for (std::uint64_t r = 1; r <= left; ++r) {
    for (VertexIndex v = 0; v < n; ++v) {
      if (graph_.is_exit(v)) {
        continue;
      }
      Offers& through = neighbours_; // each neighbour, then best_candidate's rule (kept: no allocation)
      through.ways.clear();
      through.most = 0;
      for (const ArcIndex a : graph_.out_arcs(v)) {
        const VertexIndex u = graph_.arc(a).target;
        through.add(u, most_[u], most_[u] * walk_[u].success, 1 + most_[u] * walk_[u].arcs);
      }
      const Value best = through.best();
      next_walk_[v] = best;
    }
    std::swap(walk_, next_walk_);
  }
  return graph_.is_exit(at) ? Value{1.0, 0.0} : walk_[at];
}

// Counts a survived entry into w (under the static world: that its one draw was survived), and
// returns what was known of w before, for the caller to restore.
VertexKnowledge InformationStateSolver::count_entry(VertexIndex w) {
  const VertexKnowledge before = knowledge_[w];
  if (before.survived == UINT8_MAX) {
    throw SolverLimitError("a vertex entered more than 255 times: lower the step cap");
  }
  knowledge_[w].survived = model_.settings().danger_drawn_once ? 1 : static_cast<std::uint8_t>(before.survived + 1);
  return before;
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
  if (nothing_left_to_observe(at, steps)) {
    const Value value = safest_walk(at, steps);
    memo_.emplace(std::move(state), value);
    return value;
  }
  Offers offers;
  on_path_.assign(graph_.vertex_count(), 0);
  on_path_[at] = 1;
  walk_quietly(at, steps, 0, 1.0, 0.0, offers);
  const Value value = offers.best();
  memo_.emplace(std::move(state), value);
  return value;
}

void InformationStateSolver::Offers::add(VertexIndex w, double survive, double value, double expected_arcs) {
  ways.push_back(CandidateValue{w, survive, value, expected_arcs});
  if (survive > 0) {
    most = std::max(most, value);
  }
}

// The highest value offered (exactly: the memo must hold the maximum), with the expected arcs of
// the way best_candidate takes.
InformationStateSolver::Value InformationStateSolver::Offers::best() const {
  const std::size_t chosen = best_candidate(ways);
  return chosen == ways.size() ? Value{} : Value{most, ways[chosen].arcs};
}

// Whether arriving at w after `steps` arcs observes something that matters.
bool InformationStateSolver::observes_news(VertexIndex w, std::uint64_t steps) const {
  for (const VertexIndex v : range_[w]) {
    if (news(v, w, steps)) {
      return true;
    }
  }
  return false;
}

// Between two arrivals that observe news, an optimal policy walks a simple path: a loop on the
// way observes nothing, so skipping it loses no information, saves arcs and survives at least as
// well in every world (each entry skipped is a factor ≤ 1). From `at` the decision is therefore
// the best simple path through quiet vertices (whose arrival observes nothing that matters) that
// ends at an exit or at an arrival with news, where the programme goes on. The path so far has
// `arcs` arcs (from the decision's vertex, walked after `steps`), survives with `alive`, and is
// expected to walk `expected_arcs`; `on_path_` marks its vertices, which it may not re-enter.
void InformationStateSolver::walk_quietly(VertexIndex u, std::uint64_t steps, std::uint64_t arcs, double alive,
                                          double expected_arcs, Offers& offers) {
  const std::uint64_t now = steps + arcs + 1; // arcs walked on arriving at the next vertex
  if (now > model_.settings().step_cap) {
    return;
  }
  std::vector<std::pair<double, VertexIndex>> ways; // likeliest first, out-arc order among equals
  for (const ArcIndex a : graph_.out_arcs(u)) {
    const VertexIndex w = graph_.arc(a).target;
    if (!on_path_[w]) {
      ways.emplace_back(alive * survive_entering(w), w);
    }
  }
  std::stable_sort(ways.begin(), ways.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [through, w] : ways) {
    if (through == 0 || through < offers.most - kSameValue) {
      break; // the value through w is at most `through`
    }
    const double walked = expected_arcs + alive; // the arc into w is walked if alive before it
    const VertexKnowledge before = count_entry(w);
    if (graph_.is_exit(w)) {
      offers.add(w, through, through, walked);
    } else if (observes_news(w, now)) {
      const std::vector<std::uint8_t> path = on_path_; // the decisions below walk paths of their own
      const Value after = arrive(w, now);
      on_path_ = path;
      offers.add(w, through, through * after.success, walked + through * after.arcs);
    } else {
      on_path_[w] = 1;
      walk_quietly(w, steps, arcs + 1, through, walked, offers);
      on_path_[w] = 0;
    }
    knowledge_[w] = before;
  }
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
