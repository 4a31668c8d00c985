#include "hazsim/solve/mission_solver.hpp"

#include "hazsim/engine/mission_observation_simulator.hpp"
#include "hazsim/map/hop_distances.hpp"
#include "hazsim/planners/information_model.hpp"
#include "hazsim/scenario/experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace hazsim {
namespace {

InformationSettings settings_of(const Experiment& experiment, const Modality& modality, int tau) {
  const Scenario& scenario = experiment.scenario();
  return InformationSettings{tau, scenario.sensing_range, scenario.step_cap,
                             scenario.world == WorldModel::static_world, modality.knows_map()};
}

// The oracle knows every image: the expectation, over every joint assignment of survival values,
// of the safest path's survival within the step cap (a simple path suffices: s ≤ 1). The
// assignments are enumerated vertex by vertex, nearest the start first, and a partial assignment
// whose safest walk is the same with every vertex still open at its lowest and at its highest
// survival has that value whatever the rest is: it is not split further (exact: the value is
// monotone in each survival).
class OracleSolver {
public:
  OracleSolver(const InformationModel& model, const SolveOptions& options)
      : graph_(model.graph()), step_cap_(model.settings().step_cap), max_states_(options.max_states) {
    for (VertexIndex v = 0; v < graph_.vertex_count(); ++v) {
      std::map<double, double> counted; // survival → its probability, lowest first
      double total = 0;
      for (const ImageClass& c : model.pool_of(v).classes) {
        counted[c.survival] += c.count;
        total += c.count;
      }
      auto& values = values_.emplace_back();
      for (const auto& [survival, count] : counted) {
        values.emplace_back(survival, count / total);
      }
    }
  }

  double value_from(VertexIndex start) {
    if (graph_.is_exit(start)) {
      return 1.0;
    }
    const std::vector<std::uint32_t> hops = hop_distances(graph_, start, kFarAway - 1, false);
    open_.clear();
    for (VertexIndex v = 0; v < graph_.vertex_count(); ++v) {
      if (values_[v].size() > 1 && hops[v] != kFarAway) {
        open_.push_back(v);
      }
    }
    std::stable_sort(open_.begin(), open_.end(), [&](VertexIndex a, VertexIndex b) { return hops[a] < hops[b]; });
    low_.resize(graph_.vertex_count());
    high_.resize(graph_.vertex_count());
    for (VertexIndex v = 0; v < graph_.vertex_count(); ++v) {
      low_[v] = values_[v].front().first;
      high_[v] = values_[v].back().first;
    }
    return split(start, 0);
  }

  std::uint64_t states() const { return assignments_; }

private:
  // The expected safest survival given the survivals of open_[0 … i − 1] (in low_ and high_).
  double split(VertexIndex start, std::size_t i) {
    if (++assignments_ > max_states_) {
      throw SolverLimitError(fmt::format("the oracle's value needs more than {} partial image assignments "
                                         "(--max-states)",
                                         max_states_));
    }
    const double lowest = safest(start, low_);
    if (i == open_.size() || safest(start, high_) <= lowest) {
      return lowest;
    }
    const VertexIndex v = open_[i];
    double expected = 0;
    for (const auto& [survival, p] : values_[v]) {
      low_[v] = high_[v] = survival;
      expected += p * split(start, i + 1);
    }
    low_[v] = values_[v].front().first;
    high_[v] = values_[v].back().first;
    return expected;
  }


private:
  // The largest product of survivals over the vertices entered by a walk of at most step_cap arcs
  // from `start` to an exit (layer k: walks of k arcs).
  double safest(VertexIndex start, const std::vector<double>& survival) const {
    const std::size_t n = graph_.vertex_count();
    const std::uint64_t layers = std::min<std::uint64_t>(step_cap_, n);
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
  const std::uint64_t step_cap_;
  const std::uint64_t max_states_;
  std::vector<std::vector<std::pair<double, double>>> values_; // per vertex: (survival, probability)
  std::vector<VertexIndex> open_;  // the vertices of several survivals, in the order they are split
  std::vector<double> low_, high_; // each vertex's survival, or its range while open
  std::uint64_t assignments_ = 0;
};

void require_solvable(const Experiment& experiment) {
  const Scenario& scenario = experiment.scenario();
  if (!scenario.hazard.is_frozen()) {
    throw SolverLimitError("the solver models a hazard that does not evolve and nothing that closes");
  }
  if (scenario.images == ImageDraw::fixed) {
    throw SolverLimitError("the solver models images drawn per run (images = \"per-run\"), not fixed ones");
  }
}

} // namespace

SolveResult solve_mission(const Experiment& experiment, const Modality& modality, int tau, const SolveOptions& options) {
  require_solvable(experiment);
  const MissionObservationSimulator simulator(experiment, modality);
  const InformationSettings settings = settings_of(experiment, modality, tau);
  if (options.model == SolvedModel::beliefs && modality.knows_map()) {
    throw SolverLimitError(fmt::format("the belief model is the team's beliefs about what it observes; {} observes "
                                       "nothing (use --model scenario)",
                                       modality.name()));
  }
  const InformationModel model =
      options.model == SolvedModel::beliefs
          ? InformationModel::beliefs(experiment.graph(), simulator, experiment.observations().fusion().prior, settings)
          : InformationModel(experiment.graph(), simulator, settings);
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
    OracleSolver solver(model, options);
    solve_each(solver);
  } else {
    InformationStateSolver solver(model, options.max_states);
    solve_each(solver);
  }
  return result;
}

} // namespace hazsim
