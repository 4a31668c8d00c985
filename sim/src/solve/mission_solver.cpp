#include "hazsim/solve/mission_solver.hpp"

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/map/hop_distances.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

namespace hazsim {
namespace {

// The images of one segment's pool that an observation cannot tell apart and that survive alike:
// one class per (what the modality reveals, s(I)), with how many images it holds.
struct ImageClass {
  int revealed = 0;  // y_V under vision, D̃ under full-knowledge, 0 when nothing is revealed
  double survival = 0;
  double count = 0;
};

// The classes of every segment, for one modality and τ.
std::vector<std::vector<ImageClass>> image_classes(const Experiment& experiment, const Modality& modality, int tau) {
  const ObservationModel& model = experiment.observations();
  std::vector<std::vector<ImageClass>> classes;
  for (std::uint32_t segment = 0; segment < experiment.scenario().segments.size(); ++segment) {
    std::map<std::pair<int, double>, double> counted;
    for (const std::uint32_t image : experiment.pool(segment)) {
      const PoolImage& pool_image = model.image(image);
      const int revealed = modality.kind == ModalityKind::vision           ? pool_image.vision
                           : modality.kind == ModalityKind::full_knowledge ? pool_image.mode
                                                                           : 0;
      counted[{revealed, survival_probability(pool_image.truth, tau)}] += 1;
    }
    auto& list = classes.emplace_back();
    for (const auto& [key, count] : counted) {
      list.push_back(ImageClass{key.first, key.second, count});
    }
  }
  return classes;
}

// What the team knows of one vertex: what it observed there (0: nothing yet) and how many entries
// it has survived there.
struct Knowledge {
  std::uint8_t observed = 0; // 1 + the revealed value, once observed
  std::uint8_t survived = 0;
};

class InformationStateSolver {
public:
  InformationStateSolver(const Experiment& experiment, const Modality& modality, int tau, const SolveOptions& options)
      : graph_(experiment.graph()), scenario_(experiment.scenario()), modality_(modality),
        classes_(image_classes(experiment, modality, tau)), max_states_(options.max_states),
        static_world_(scenario_.world == WorldModel::static_world),
        reveals_(modality.kind == ModalityKind::vision || modality.kind == ModalityKind::full_knowledge),
        knowledge_(graph_.vertex_count()) {
    range_.resize(graph_.vertex_count());
    for (VertexIndex v = 0; v < graph_.vertex_count(); ++v) {
      range_[v] = within_range(v);
    }
  }

  double value_from(VertexIndex start) {
    if (graph_.is_exit(start)) {
      return 1.0;
    }
    std::fill(knowledge_.begin(), knowledge_.end(), Knowledge{});
    if (modality_.kind == ModalityKind::full_knowledge) { // every D̃ is known from the start
      std::vector<VertexIndex> all(graph_.vertex_count());
      for (VertexIndex v = 0; v < all.size(); ++v) {
        all[v] = v;
      }
      return observe(all, 0, start, 0);
    }
    return arrive(start, 0);
  }

  std::uint64_t states() const { return memo_.size(); }

private:
  const std::vector<ImageClass>& classes_of(VertexIndex v) const {
    return classes_[scenario_.segment_of_vertex[v]];
  }

  // The weight of class c given what is known of v: its images, those the observation allows, each
  // weighted by the likelihood of the entries survived so far.
  double weight(const ImageClass& c, const Knowledge& k) const {
    if (k.observed != 0 && c.revealed + 1 != k.observed) {
      return 0;
    }
    double w = c.count;
    for (int entry = 0; entry < k.survived; ++entry) {
      w *= c.survival;
    }
    return w;
  }

  double survive_entering(VertexIndex v) const {
    const Knowledge& k = knowledge_[v];
    if (static_world_ && k.survived > 0) {
      return 1.0; // the one draw of this run was survived before
    }
    double total = 0, survive = 0;
    for (const ImageClass& c : classes_of(v)) {
      const double w = weight(c, k);
      total += w;
      survive += w * c.survival;
    }
    return total > 0 ? survive / total : 0.0;
  }

  // The vertices an arrival at v may observe: within the sensing range along arcs, not v.
  std::vector<VertexIndex> within_range(VertexIndex from) const {
    const std::vector<std::uint32_t> hops = hop_distances(graph_, from, scenario_.sensing_range, false);
    std::vector<VertexIndex> found;
    for (VertexIndex w = 0; w < hops.size(); ++w) {
      if (w != from && hops[w] != kFarAway) {
        found.push_back(w);
      }
    }
    return found;
  }

  double arrive(VertexIndex v, std::uint64_t steps) {
    if (!reveals_) {
      return decide(v, steps); // nothing an observation could tell
    }
    std::vector<VertexIndex> fresh;
    for (const VertexIndex w : range_[v]) {
      if (knowledge_[w].observed == 0) {
        fresh.push_back(w);
      }
    }
    return observe(fresh, 0, v, steps);
  }

  // The expectation over what observing fresh[i…] reveals (independent vertices, one at a time).
  double observe(const std::vector<VertexIndex>& fresh, std::size_t i, VertexIndex at, std::uint64_t steps) {
    if (i == fresh.size()) {
      return decide(at, steps);
    }
    const VertexIndex w = fresh[i];
    std::map<int, double> revealed; // P(revealed value), given the entries survived at w so far
    double total = 0;
    for (const ImageClass& c : classes_of(w)) {
      const double p = weight(c, knowledge_[w]);
      revealed[c.revealed] += p;
      total += p;
    }
    double value = 0;
    for (const auto& [what, p] : revealed) {
      if (p == 0) {
        continue;
      }
      knowledge_[w].observed = static_cast<std::uint8_t>(what + 1);
      value += p / total * observe(fresh, i + 1, at, steps);
    }
    knowledge_[w].observed = 0;
    return value;
  }

  std::string key(VertexIndex at, std::uint64_t steps) const {
    std::string packed(sizeof(VertexIndex) + sizeof(std::uint32_t) + 2 * knowledge_.size(), '\0');
    const auto step_count = static_cast<std::uint32_t>(steps);
    std::memcpy(packed.data(), &at, sizeof at);
    std::memcpy(packed.data() + sizeof at, &step_count, sizeof step_count);
    std::size_t offset = sizeof at + sizeof step_count;
    for (const Knowledge& k : knowledge_) {
      packed[offset++] = static_cast<char>(k.observed);
      packed[offset++] = static_cast<char>(k.survived);
    }
    return packed;
  }

  // The team at `at` after `steps` arcs chooses the next vertex: the best of P(survive entering w) ×
  // the value after it (1 at an exit); 0 at the step cap or with no way on.
  double decide(VertexIndex at, std::uint64_t steps) {
    if (steps >= scenario_.step_cap) {
      return 0;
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
    double best = 0;
    for (const ArcIndex a : graph_.out_arcs(at)) {
      const VertexIndex w = graph_.arc(a).target;
      const double survive = survive_entering(w);
      if (survive == 0) {
        continue;
      }
      const Knowledge before = knowledge_[w];
      if (knowledge_[w].survived == UINT8_MAX) {
        throw SolverLimitError("a vertex entered more than 255 times: lower the step cap");
      }
      knowledge_[w].survived = static_world_ ? 1 : static_cast<std::uint8_t>(before.survived + 1);
      const double after = graph_.is_exit(w) ? 1.0 : arrive(w, steps + 1);
      knowledge_[w] = before;
      best = std::max(best, survive * after);
    }
    memo_.emplace(std::move(state), best);
    return best;
  }

  const Graph& graph_;
  const Scenario& scenario_;
  const Modality& modality_;
  const std::vector<std::vector<ImageClass>> classes_;
  const std::uint64_t max_states_;
  const bool static_world_;
  const bool reveals_;
  std::vector<std::vector<VertexIndex>> range_;
  std::vector<Knowledge> knowledge_;
  std::unordered_map<std::string, double> memo_;
};

// The oracle knows every image: the expectation, over every joint assignment of survival values,
// of the safest path's survival within the step cap (a simple path suffices: s ≤ 1).
class OracleSolver {
public:
  OracleSolver(const Experiment& experiment, int tau, const SolveOptions& options)
      : graph_(experiment.graph()), scenario_(experiment.scenario()) {
    // Per vertex: its distinct survival values and their probabilities.
    const auto classes = image_classes(experiment, Modality{ModalityKind::no_sensor}, tau);
    double assignments = 1;
    for (VertexIndex v = 0; v < graph_.vertex_count(); ++v) {
      const auto& of_segment = classes[scenario_.segment_of_vertex[v]];
      double total = 0;
      for (const ImageClass& c : of_segment) {
        total += c.count;
      }
      auto& values = values_.emplace_back();
      for (const ImageClass& c : of_segment) {
        values.emplace_back(c.survival, c.count / total);
      }
      assignments *= static_cast<double>(values.size());
    }
    if (assignments > static_cast<double>(options.max_states)) {
      throw SolverLimitError(fmt::format("the oracle's value needs {:.3g} joint image assignments, more than {} "
                                         "(--max-states)",
                                         assignments, options.max_states));
    }
    assignments_ = static_cast<std::uint64_t>(assignments);
  }

  double value_from(VertexIndex start) {
    if (graph_.is_exit(start)) {
      return 1.0;
    }
    std::vector<std::size_t> choice(graph_.vertex_count(), 0);
    std::vector<double> survival(graph_.vertex_count());
    double expected = 0;
    while (true) {
      double p = 1;
      for (VertexIndex v = 0; v < choice.size(); ++v) {
        survival[v] = values_[v][choice[v]].first;
        p *= values_[v][choice[v]].second;
      }
      expected += p * safest(start, survival);
      std::size_t v = 0; // the next assignment, as an odometer
      while (v < choice.size() && ++choice[v] == values_[v].size()) {
        choice[v++] = 0;
      }
      if (v == choice.size()) {
        return expected;
      }
    }
  }

  std::uint64_t states() const { return assignments_; }

private:
  // The largest product of survivals over the vertices entered by a walk of at most step_cap arcs
  // from `start` to an exit (layer k: walks of k arcs).
  double safest(VertexIndex start, const std::vector<double>& survival) const {
    const std::size_t n = graph_.vertex_count();
    const std::uint64_t layers = std::min<std::uint64_t>(scenario_.step_cap, n);
    std::vector<double> current(n, 0), next(n, 0);
    current[start] = 1;
    double best = 0;
    for (std::uint64_t k = 0; k < layers; ++k) {
      std::fill(next.begin(), next.end(), 0.0);
      for (VertexIndex u = 0; u < n; ++u) {
        if (current[u] == 0 || (graph_.is_exit(u) && k > 0)) {
          continue; // a walk ends at the first exit it enters
        }
        for (const ArcIndex a : graph_.out_arcs(u)) {
          const VertexIndex w = graph_.arc(a).target;
          next[w] = std::max(next[w], current[u] * survival[w]);
        }
      }
      for (const VertexIndex exit : graph_.exits()) {
        best = std::max(best, next[exit]);
      }
      std::swap(current, next);
    }
    return best;
  }

  const Graph& graph_;
  const Scenario& scenario_;
  std::vector<std::vector<std::pair<double, double>>> values_; // per vertex: (survival, probability)
  std::uint64_t assignments_ = 0;
};

void require_solvable(const Experiment& experiment, const Modality& modality) {
  const Scenario& scenario = experiment.scenario();
  if (!scenario.hazard.is_frozen()) {
    throw SolverLimitError("the solver models a hazard that does not evolve and nothing that closes");
  }
  if (scenario.images == ImageDraw::fixed) {
    throw SolverLimitError("the solver models images drawn per run (images = \"per-run\"), not fixed ones");
  }
  switch (modality.kind) {
  case ModalityKind::no_sensor:
  case ModalityKind::vision:
  case ModalityKind::full_knowledge:
  case ModalityKind::oracle: return;
  default:
    throw SolverLimitError(fmt::format("modality {} is not solved yet: the solver supports no-sensor, vision, "
                                       "full-knowledge and oracle",
                                       modality.name()));
  }
}

} // namespace

SolveResult solve_mission(const Experiment& experiment, const Modality& modality, int tau, const SolveOptions& options) {
  require_solvable(experiment, modality);
  SolveResult result;
  const auto solve_each = [&](auto& solver) {
    for (const VertexIndex start : experiment.scenario().starts) {
      result.starts.push_back(StartValue{start, solver.value_from(start)});
      result.success += result.starts.back().success;
    }
    result.success /= static_cast<double>(result.starts.size());
    result.states = solver.states();
  };
  if (modality.kind == ModalityKind::oracle) {
    OracleSolver solver(experiment, tau, options);
    solve_each(solver);
  } else {
    InformationStateSolver solver(experiment, modality, tau, options);
    solve_each(solver);
  }
  return result;
}

} // namespace hazsim
