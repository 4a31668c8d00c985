// The planning limit (solve/mission_solver.hpp) against brute force on maps of at most 6 vertices:
// an expectimax over the *joint* posterior of every world (every vertex's image, and under the
// static world whether each vertex's one draw is survivable), conditioned on the whole history —
// no factorisation per vertex, no grouping of images — which is the best any policy can do; the
// oracle against an enumeration of every simple path in every world; and no built-in planner above
// the limit in a sweep.

#include "hazsim/engine/mission.hpp"
#include "hazsim/engine/sweep.hpp"
#include "hazsim/fusion/fusion.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/solve/mission_solver.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <unordered_map>

namespace hazsim {
namespace {

using testing::SmallInputs;

// The diamond of sim_fixtures.hpp (s → a → e, s → b → e, a dead end s → d), or a 6-vertex ladder
// with two exits: the start and the dead end or the exits calm (two test images), every other
// vertex any of the four test images.
std::string scenario(const SmallInputs& inputs, bool ladder, const std::string& world, std::uint64_t step_cap) {
  if (ladder) {
    testing::write_text(inputs.dir / "ladder.json", R"({"directed": false, "multigraph": false, "graph": {},
 "nodes": [{"id": "s", "x": 0, "y": 0}, {"id": "a", "x": 1, "y": 1}, {"id": "b", "x": 1, "y": -1},
           {"id": "c", "x": 2, "y": 1}, {"id": "x", "x": 3, "y": 1, "exit": true}, {"id": "y", "x": 2, "y": -1, "exit": true}],
 "links": [{"source": "s", "target": "a"}, {"source": "s", "target": "b"}, {"source": "a", "target": "b"},
           {"source": "a", "target": "c"}, {"source": "c", "target": "x"}, {"source": "b", "target": "y"},
           {"source": "c", "target": "b"}]})");
  }
  return fmt::format(R"(name = "tiny"
seed = 3
runs = 4000
taus = [1, 2, 3, 4]
start = "s"
world = "{}"
step_cap = {}

[map]
file = "{}"

[[segments]]
name = "calm"
vertices = {}
scenes = ["Calm/Room_1"]

[[segments]]
name = "mixed"
vertices = "remaining"
scenes = ["Calm/Room_1", "Fire/Hall_2"]

[[planners]]
name = "risk-aware"
modalities = ["no-sensor", "vision", "L-1", "VL-1", "VL-2", "full-knowledge", "oracle"]

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]
)",
                     world, step_cap, ladder ? "ladder.json" : "diamond.json",
                     ladder ? R"(["s", "x", "y"])" : R"(["s", "d"])");
}

// One world: per vertex, its image, what its observation shows (a code of y_V and the sorted
// predictions of the words said) and, under the static world, whether its one draw is survivable.
struct World {
  std::vector<std::uint32_t> image;
  std::vector<int> shown;
  std::vector<std::uint8_t> survivable;
  double probability = 0;
};

class BruteForce {
public:
  BruteForce(const Experiment& experiment, const Modality& modality, int tau)
      : experiment_(experiment), graph_(experiment.graph()), modality_(modality), tau_(tau),
        static_world_(experiment.scenario().world == WorldModel::static_world) {
    const std::size_t n = graph_.vertex_count();
    std::vector<World> partial{World{{}, {}, {}, 1.0}};
    for (VertexIndex v = 0; v < n; ++v) {
      const auto pool = experiment.pool(experiment.scenario().segment_of_vertex[v]);
      std::vector<World> grown;
      for (const World& world : partial) {
        for (const std::uint32_t image : pool) {
          const double s = survival(image);
          for (const auto& [shown, p_shown] : observations(image)) {
            for (const int survivable : static_world_ ? std::vector<int>{1, 0} : std::vector<int>{1}) {
              World next = world;
              next.image.push_back(image);
              next.shown.push_back(shown);
              next.survivable.push_back(static_cast<std::uint8_t>(survivable));
              next.probability *= p_shown * (static_world_ ? (survivable ? s : 1 - s) : 1.0) /
                                  static_cast<double>(pool.size());
              grown.push_back(std::move(next));
            }
          }
        }
      }
      partial = std::move(grown);
    }
    worlds_ = std::move(partial);
  }

  double value(VertexIndex start) {
    std::vector<double> weights;
    for (const World& world : worlds_) {
      weights.push_back(world.probability);
    }
    std::vector<std::uint8_t> observed(graph_.vertex_count(), 0);
    if (graph_.is_exit(start)) {
      return 1;
    }
    if (modality_.kind == ModalityKind::full_knowledge) {
      std::fill(observed.begin(), observed.end(), 1);
      return split(weights, observed, all_vertices(), start, 0);
    }
    return arrive(weights, observed, start, 0);
  }

private:
  double survival(std::uint32_t image) const {
    return survival_probability(experiment_.observations().image(image).truth, tau_);
  }
  // What observing the image may show, with its probability, by enumerating every k-subset of
  // its usable words (read from the dataset and the language cache, not from the observation
  // model): y_V × 1000 + the words' sorted predictions as decimal digits.
  std::map<int, double> observations(std::uint32_t image) const {
    const PoolImage& pool_image = experiment_.observations().image(image);
    if (modality_.kind == ModalityKind::full_knowledge) {
      return {{pool_image.mode, 1.0}};
    }
    const int vision = modality_.uses_vision() ? pool_image.vision * 1000 : 0;
    if (!modality_.uses_language()) {
      return {{vision, 1.0}};
    }
    const LanguageCache& language = *experiment_.inputs().language;
    const KeywordTuple* first = experiment_.inputs().dataset->keywords().data();
    std::vector<int> predictions;
    for (const KeywordTuple& tuple : experiment_.inputs().dataset->keywords_of(pool_image.dataset_index)) {
      if (language.usable(static_cast<std::size_t>(&tuple - first))) {
        predictions.push_back(language.prediction[static_cast<std::size_t>(&tuple - first)]);
      }
    }
    std::map<int, double> shown;
    std::size_t subsets = 0;
    std::vector<int> said;
    const std::function<void(std::size_t)> choose = [&](std::size_t from) {
      if (said.size() == static_cast<std::size_t>(modality_.words)) {
        std::vector<int> sorted = said;
        std::sort(sorted.begin(), sorted.end());
        int code = 0;
        for (const int p : sorted) {
          code = code * 10 + p;
        }
        shown[vision + code] += 1;
        ++subsets;
        return;
      }
      for (std::size_t i = from; i < predictions.size(); ++i) {
        said.push_back(predictions[i]);
        choose(i + 1);
        said.pop_back();
      }
    };
    choose(0);
    for (auto& [code, count] : shown) {
      count /= static_cast<double>(subsets);
    }
    return shown;
  }
  std::vector<VertexIndex> all_vertices() const {
    std::vector<VertexIndex> all(graph_.vertex_count());
    for (VertexIndex v = 0; v < all.size(); ++v) {
      all[v] = v;
    }
    return all;
  }

  // Arriving at v: the out-neighbours not yet observed are observed (the sensing range is 1).
  double arrive(const std::vector<double>& weights, std::vector<std::uint8_t> observed, VertexIndex v,
                std::uint64_t steps) {
    std::vector<VertexIndex> fresh;
    for (const ArcIndex a : graph_.out_arcs(v)) {
      const VertexIndex w = graph_.arc(a).target;
      if (!observed[w]) {
        observed[w] = 1;
        fresh.push_back(w);
      }
    }
    return split(weights, observed, fresh, v, steps);
  }

  // The expectation over what `fresh` reveals, jointly: worlds grouped by the revealed values.
  double split(const std::vector<double>& weights, const std::vector<std::uint8_t>& observed,
               const std::vector<VertexIndex>& fresh, VertexIndex at, std::uint64_t steps) {
    std::map<std::vector<int>, std::vector<double>> groups;
    for (std::size_t i = 0; i < worlds_.size(); ++i) {
      std::vector<int> seen;
      for (const VertexIndex w : fresh) {
        seen.push_back(worlds_[i].shown[w]);
      }
      auto found = groups.find(seen);
      if (found == groups.end()) {
        found = groups.emplace(seen, std::vector<double>(worlds_.size(), 0.0)).first;
      }
      found->second[i] = weights[i];
    }
    double total = 0, value = 0;
    for (const auto& [seen, group] : groups) {
      double mass = 0;
      for (const double w : group) {
        mass += w;
      }
      if (mass > 0) {
        total += mass;
        value += mass * decide(group, observed, at, steps);
      }
    }
    return total > 0 ? value / total : 0;
  }

  double decide(const std::vector<double>& weights, const std::vector<std::uint8_t>& observed, VertexIndex at,
                std::uint64_t steps) {
    if (steps >= experiment_.scenario().step_cap) {
      return 0;
    }
    // Memoised on the whole history's consequence: where, when, what was observed and the joint
    // posterior itself (bit for bit), so two histories merge only when they are the same state.
    std::string state(reinterpret_cast<const char*>(weights.data()), weights.size() * sizeof(double));
    state.append(observed.begin(), observed.end());
    state += fmt::format("|{}|{}", at, steps);
    if (const auto found = memo_.find(state); found != memo_.end()) {
      return found->second;
    }
    double total = 0;
    for (const double w : weights) {
      total += w;
    }
    double best = 0;
    for (const ArcIndex a : graph_.out_arcs(at)) {
      const VertexIndex w = graph_.arc(a).target;
      std::vector<double> after(weights.size());
      double survived = 0;
      for (std::size_t i = 0; i < worlds_.size(); ++i) {
        const double s = static_world_ ? worlds_[i].survivable[w] : survival(worlds_[i].image[w]);
        after[i] = weights[i] * s;
        survived += after[i];
      }
      if (survived == 0) {
        continue;
      }
      const double next = graph_.is_exit(w) ? 1.0 : arrive(after, observed, w, steps + 1);
      best = std::max(best, survived / total * next);
    }
    memo_.emplace(std::move(state), best);
    return best;
  }

  const Experiment& experiment_;
  const Graph& graph_;
  const Modality modality_;
  const int tau_;
  const bool static_world_;
  std::vector<World> worlds_;
  std::unordered_map<std::string, double> memo_;
};

class MissionSolverTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();
  std::unique_ptr<LoadedExperiment> load(bool ladder, const std::string& world, std::uint64_t step_cap) {
    return load_experiment(inputs.write_scenario(scenario(inputs, ladder, world, step_cap)), inputs.files, registry);
  }
};

TEST_F(MissionSolverTest, EqualsTheBestOfEveryPolicyByBruteForceOnTinyMaps) {
  std::size_t compared = 0;
  // (The ladder's static worlds, 4³·8³ of them, make the brute force too slow for a test.)
  for (const auto& [ladder, world] : {std::pair{false, "per-transition"}, std::pair{false, "static"},
                                      std::pair{true, "per-transition"}}) {
    {
      const auto loaded = load(ladder, world, ladder ? 5 : 4);
      const Experiment& experiment = *loaded->experiment;
      for (const char* name : {"no-sensor", "vision", "full-knowledge", "L-1", "VL-1"}) {
        if ((ladder || std::string_view(world) == "static") && std::string_view(name).find('L') != std::string_view::npos) {
          continue; // the worlds with words are too many for the brute force beyond the per-transition diamond
        }
        const Modality modality = *parse_modality(name);
        for (int tau = 1; tau <= 4; ++tau) {
          // VL-1's brute force takes 13–23 s per τ: τ = 1 only (L-1, 1 s, at every τ; VL-2 is
          // checked against a sweep below).
          if (modality.words > 0 && modality.uses_vision() && tau != 1) {
            continue;
          }
          const SolveResult solved = solve_mission(experiment, modality, tau);
          BruteForce brute(experiment, modality, tau);
          const double expected = brute.value(experiment.scenario().starts.front());
          EXPECT_NEAR(solved.success, expected, 1e-12)
              << (ladder ? "ladder" : "diamond") << ", " << world << ", " << name << ", τ = " << tau;
          EXPECT_GT(solved.states, 0u);
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 36u + 4u + 1u);
}

// Every simple path from s to an exit in every world: the oracle knows the world, so its best is
// the safest of them (the step cap is longer than any simple path here).
TEST_F(MissionSolverTest, TheOracleIsTheExpectedSafestPathOverEveryWorld) {
  const auto loaded = load(true, "per-transition", 24);
  const Experiment& experiment = *loaded->experiment;
  const Graph& graph = experiment.graph();
  const std::size_t n = graph.vertex_count();
  for (int tau = 1; tau <= 4; ++tau) {
    std::vector<std::vector<double>> s(n); // per vertex: the survival of each image of its pool
    double worlds_expected = 1;
    for (VertexIndex v = 0; v < n; ++v) {
      for (const std::uint32_t image : experiment.pool(experiment.scenario().segment_of_vertex[v])) {
        s[v].push_back(survival_probability(experiment.observations().image(image).truth, tau));
      }
      worlds_expected *= static_cast<double>(s[v].size());
    }
    double expected = 0;
    std::vector<std::size_t> choice(n, 0);
    std::size_t worlds = 0;
    do {
      double best = 0;
      std::vector<std::uint8_t> on_path(n, 0);
      const std::function<void(VertexIndex, double)> walk = [&](VertexIndex v, double survived) {
        if (graph.is_exit(v)) {
          best = std::max(best, survived);
          return;
        }
        on_path[v] = 1;
        for (const ArcIndex a : graph.out_arcs(v)) {
          const VertexIndex w = graph.arc(a).target;
          if (!on_path[w]) {
            walk(w, survived * s[w][choice[w]]);
          }
        }
        on_path[v] = 0;
      };
      walk(*graph.find("s"), 1.0);
      expected += best / worlds_expected;
      ++worlds;
      std::size_t v = 0;
      while (v < n && ++choice[v] == s[v].size()) {
        choice[v++] = 0;
      }
      if (v == n) {
        break;
      }
    } while (true);
    const SolveResult solved = solve_mission(experiment, *parse_modality("oracle"), tau);
    EXPECT_NEAR(solved.success, expected, 1e-12) << "τ = " << tau;
    EXPECT_EQ(static_cast<double>(worlds), worlds_expected);
  }
}

// The limit is a limit: over the sweep's 4000 runs no built-in planner's success exceeds it by
// more than three standard errors, at any τ, for any modality it solves.
TEST_F(MissionSolverTest, NoPlannerBeatsTheLimitInASweep) {
  const auto loaded = load(true, "per-transition", 8);
  const Experiment& experiment = *loaded->experiment;
  const SweepOutcome outcome = run_sweep(experiment, registry);
  std::size_t checked = 0;
  for (std::size_t cell = 0; cell < experiment.cells().size(); ++cell) {
    const Cell& c = experiment.cells()[cell];
    const double limit = solve_mission(experiment, c.modality, c.tau).success;
    const auto kRuns = static_cast<double>(outcome.totals[cell].runs);
    const double rate = static_cast<double>(outcome.totals[cell].successes) / kRuns;
    const double se = std::sqrt(std::max(limit * (1 - limit), 1e-4) / static_cast<double>(kRuns));
    EXPECT_LE(rate, limit + 3 * se) << experiment.cell_name(cell) << ": " << rate << " above the limit " << limit;
    ++checked;
  }
  EXPECT_EQ(checked, 4u * 8u);
}

// The team's belief model: without a sensor every vertex survives with Σ_{d≤τ} p(d) and nothing
// is learnt, so the optimum is that to the power of the fewest arcs to an exit (2 on the diamond);
// sensing never lowers it; full-knowledge and the oracle are not beliefs.
TEST_F(MissionSolverTest, TheBeliefModelsOptimumWithoutSensingIsTheShortestPathsProduct) {
  const auto loaded = load(false, "per-transition", 6);
  const Experiment& experiment = *loaded->experiment;
  const SolveOptions beliefs{2'000'000, SolvedModel::beliefs};
  for (int tau = 1; tau <= 4; ++tau) {
    const double survive = tau / 5.0; // the uniform prior
    const double blind = solve_mission(experiment, *parse_modality("no-sensor"), tau, beliefs).success;
    EXPECT_NEAR(blind, survive * survive, 1e-12) << "τ = " << tau;
    for (const char* name : {"vision", "L-1", "VL-1"}) {
      EXPECT_GE(solve_mission(experiment, *parse_modality(name), tau, beliefs).success, blind - 1e-12) << name;
    }
  }
  EXPECT_THROW(solve_mission(experiment, *parse_modality("oracle"), 2, beliefs), SolverLimitError);
  EXPECT_THROW(solve_mission(experiment, *parse_modality("full-knowledge"), 2, beliefs), SolverLimitError);
}

TEST_F(MissionSolverTest, RefusesWhatItDoesNotModelAndBeyondItsStateLimit) {
  const auto loaded = load(true, "per-transition", 24);
  const Experiment& experiment = *loaded->experiment;
  EXPECT_THROW(solve_mission(experiment, *parse_modality("vision"), 2, SolveOptions{3}), SolverLimitError);
  EXPECT_THROW(solve_mission(experiment, *parse_modality("oracle"), 2, SolveOptions{2}), SolverLimitError);
}

} // namespace
} // namespace hazsim
