#include "hazsim/solve/mission_solver.hpp"

#include "hazsim/engine/mission_observation_simulator.hpp"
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
// of the safest path's survival within the step cap (a simple path suffices: s ≤ 1).
class OracleSolver {
public:
  OracleSolver(const InformationModel& model, const SolveOptions& options)
      : graph_(model.graph()), step_cap_(model.settings().step_cap) {
    // Per vertex: its distinct survival values and their probabilities.
    double assignments = 1;
    for (VertexIndex v = 0; v < graph_.vertex_count(); ++v) {
      std::map<double, double> counted;
      double total = 0;
      for (const ImageClass& c : model.pool_of(v).classes) {
        counted[c.survival] += c.count;
        total += c.count;
      }
      auto& values = values_.emplace_back();
      for (const auto& [survival, count] : counted) {
        values.emplace_back(survival, count / total);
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
  std::vector<std::vector<std::pair<double, double>>> values_; // per vertex: (survival, probability)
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
  const InformationModel model(experiment.graph(), simulator, settings_of(experiment, modality, tau));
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
