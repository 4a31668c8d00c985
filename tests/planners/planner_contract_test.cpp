// The contract every registered planner must keep (after OMPL's one fixture that every planner
// passes), run for each built-in on random graphs and beliefs:
//   - it answers an out-neighbour of the current vertex, or kNoVertex (only when no exit is
//     reachable along arcs, for the built-ins, which never give up while a way exists);
//   - its answer is a function of the query and its random stream (two instances agree, and an
//     instance agrees with itself after begin_mission, whatever it saw before);
//   - both hold too when the query gives an observed mask and an ObservationSimulator, which the
//     planners that sample worlds (hindsight, pomcp) plan on;
//   - a mission can follow its answers to an exit when all vertices are safe;
//   - its declared parameters resolve to their defaults, and an unknown parameter is refused;
//   - it never answers a vertex or an arc the query says is closed, and gives up only when the
//     closures cut every way out (docs/semantics.md §3.8);
//   - it keeps the first two clauses when the query carries time and a known evolving hazard;
//   - it keeps the first three on queries a mission can pose, beliefs its observations can give
//     (the one clause `optimal`, which plans in the scenario's model, is held to besides these).
// A plug-in author can run the same checks on a plug-in by registering it in `contract_registry`.

#include "hazsim/fusion/fusion.hpp"
#include "hazsim/map/graph.hpp"
#include "hazsim/planners/planner_registry.hpp"

#include "exit_reachability.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <array>

namespace hazsim {
namespace {

PlannerRegistry contract_registry() { return PlannerRegistry::with_builtins(); }

// A random connected-ish directed graph: a random spanning path (so something reaches an exit),
// extra random arcs both ways, one or two exits, and sometimes a vertex with no way out.
Graph random_graph(std::uint64_t seed) {
  RandomStream random(seed, RandomPurpose::test, 1);
  const std::uint32_t n = 3 + static_cast<std::uint32_t>(random.below(12));
  GraphBuilder builder("contract", true);
  for (std::uint32_t v = 0; v < n; ++v) {
    Vertex vertex;
    vertex.id = std::to_string(v);
    vertex.has_position = true;
    vertex.x = random.uniform() * 10;
    vertex.y = random.uniform() * 10;
    builder.add_vertex(vertex, "vertex");
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> links;
  const auto link = [&](std::uint32_t a, std::uint32_t b) {
    if (a != b && links.insert({a, b}).second) {
      builder.add_link(std::to_string(a), std::to_string(b), std::nullopt, "link");
    }
  };
  for (std::uint32_t v = 0; v + 2 < n; ++v) { // vertex n − 1 is left isolated: a dead end
    link(v, v + 1);
    link(v + 1, v);
  }
  for (std::uint32_t extra = 0; extra < n; ++extra) {
    link(static_cast<std::uint32_t>(random.below(n - 1)), static_cast<std::uint32_t>(random.below(n - 1)));
  }
  link(n - 1, 0); // the dead end can leave, but nothing enters it
  builder.set_exit(std::to_string(n - 2), true, "exit");
  if (random.below(2) == 0) {
    builder.set_exit("0", true, "exit");
  }
  return std::move(builder).build();
}

struct RandomBeliefs {
  std::vector<DangerPmf> belief;
  std::vector<double> survival;
  RandomBeliefs(const Graph& graph, std::uint64_t seed, int tau) {
    RandomStream random(seed, RandomPurpose::test, 2);
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      DangerPmf pmf{};
      double total = 0;
      for (double& p : pmf) {
        p = random.uniform() + 1e-3;
        total += p;
      }
      double survives = 0;
      for (int d = 0; d < kDangerLevels; ++d) {
        pmf[static_cast<std::size_t>(d)] /= total;
        survives += d < tau ? pmf[static_cast<std::size_t>(d)] : 0;
      }
      belief.push_back(pmf);
      survival.push_back(std::min(survives, 1.0));
    }
  }
};

VertexIndex ask(Planner& planner, const Graph& graph, const RandomBeliefs& beliefs, VertexIndex at, std::uint64_t step,
                std::uint64_t revision, int tau) {
  RandomStream random(99, RandomPurpose::planner, 7, step);
  const PlanningQuery query{graph, at, beliefs.belief, beliefs.survival, revision, tau, graph.exits(), step, random};
  return planner.next_vertex(query);
}

// Sensing to simulate: five images, image i all at level i + 1; every vertex may show any of them,
// and observing one tells its truth.
class FiveLevelsSimulator final : public ObservationSimulator {
public:
  FiveLevelsSimulator() {
    for (std::uint32_t i = 0; i < kDangerLevels; ++i) {
      truths_[i][i] = 1;
    }
  }
  std::uint32_t image_count() const override { return kDangerLevels; }
  std::span<const std::uint32_t> pool(VertexIndex) const override { return images_; }
  std::uint32_t sample_image(VertexIndex, RandomStream& random) const override {
    return static_cast<std::uint32_t>(random.below(kDangerLevels));
  }
  std::uint32_t sample_image_from_prior(RandomStream& random) const override { return sample_image(0, random); }
  std::uint32_t sample_image_of_level(int level, RandomStream&) const override {
    return static_cast<std::uint32_t>(level - 1); // image i is level i + 1
  }
  const DangerPmf& truth(std::uint32_t image) const override { return truths_[image]; }
  int sample_danger(std::uint32_t image, RandomStream&) const override { return static_cast<int>(image) + 1; }
  DangerPmf observe(std::uint32_t image, RandomStream&) const override { return truths_[image]; }
  std::vector<BeliefOutcome> outcomes(std::uint32_t image) const override { return {{truths_[image], 1.0}}; }
  std::vector<BeliefOutcome> belief_model_outcomes(int) const override { return {{DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2}, 1.0}}; }

private:
  std::vector<std::uint32_t> images_{0, 1, 2, 3, 4};
  std::array<DangerPmf, kDangerLevels> truths_{};
};

// A query as a mission poses it: an observed mask (every other vertex, from `seed`), a simulator,
// the prior, a sensing range and the arcs left.
VertexIndex ask_with_sensing(Planner& planner, const Graph& graph, const RandomBeliefs& beliefs, VertexIndex at,
                             std::uint64_t seed, int tau) {
  static const FiveLevelsSimulator simulator;
  std::vector<std::uint8_t> observed(graph.vertex_count());
  for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
    observed[v] = (v + seed) % 2 == 0 || v == at ? 1 : 0;
  }
  RandomStream random(99, RandomPurpose::planner, seed, at);
  const PlanningQuery query{graph, at, beliefs.belief, beliefs.survival, 1, tau, graph.exits(), 0, random, {}, true,
                            observed, "vision", seed, 1 + static_cast<std::uint32_t>(seed % 2),
                            DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2}, 4 * graph.vertex_count(), &simulator};
  return planner.next_vertex(query);
}

// `next`, a planner's answer at `at`, is an out-neighbour, or kNoVertex where no exit is reachable.
void expect_neighbour_or_no_way_out(const std::string& planner, const Graph& graph, VertexIndex at, VertexIndex next,
                                    std::uint64_t seed) {
  // Kept in a variable: a lambda returning `reached[exit]` of a temporary would return a
  // vector<bool> reference into a destroyed vector (ASan found it).
  const std::vector<bool> reached = reachable_from(graph, at);
  const bool reachable = std::any_of(graph.exits().begin(), graph.exits().end(),
                                     [&](VertexIndex exit) -> bool { return reached[exit]; });
  if (next == kNoVertex) {
    EXPECT_FALSE(reachable) << planner << " gave up at " << at << " (seed " << seed << ")";
  } else {
    EXPECT_TRUE(graph.find_arc(at, next).has_value()) << planner << " jumped " << at << " → " << next;
  }
}

class PlannerContract : public ::testing::TestWithParam<std::string> {
protected:
  PlannerRegistry registry = contract_registry();
  std::unique_ptr<Planner> make() const { return registry.create(GetParam(), PlannerParameters{}); }
  // `optimal` plans in the scenario's model: a query whose beliefs no observation of that model
  // gives (these random beliefs) is a PlannerError by design. Its contract is checked on real
  // missions in tests/planners/optimal_planner_test.cpp.
  bool plans_in_its_model() const { return GetParam() == "optimal"; }
};

#define SKIP_A_PLANNER_OF_ITS_MODEL()                                                                              \
  if (plans_in_its_model()) {                                                                                      \
    GTEST_SKIP() << GetParam() << " needs queries its model can give: see optimal_planner_test.cpp";               \
  }

TEST_P(PlannerContract, AnswersANeighbourOrNoVertexOnlyWhenNoExitIsReachable) {
  SKIP_A_PLANNER_OF_ITS_MODEL();
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Graph graph = random_graph(seed);
    const RandomBeliefs beliefs(graph, seed, 2);
    const auto planner = make();
    for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
      if (graph.is_exit(at)) {
        continue;
      }
      planner->begin_mission(MissionStart{graph, at, 2, graph.exits()});
      const VertexIndex next = ask(*planner, graph, beliefs, at, 0, 1, 2);
      expect_neighbour_or_no_way_out(GetParam(), graph, at, next, seed);
    }
  }
}

TEST_P(PlannerContract, IsDeterministicAndForgetsOldMissionsAtBeginMission) {
  SKIP_A_PLANNER_OF_ITS_MODEL();
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const Graph graph = random_graph(seed);
    const Graph other = random_graph(seed + 1000);
    const RandomBeliefs beliefs(graph, seed, 3);
    const RandomBeliefs other_beliefs(other, seed, 1);
    const auto fresh = make();
    const auto used = make();
    // `used` first plans a mission on another map with other beliefs and τ.
    used->begin_mission(MissionStart{other, 0, 1, other.exits()});
    (void)ask(*used, other, other_beliefs, 0, 0, 5, 1);
    for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
      fresh->begin_mission(MissionStart{graph, at, 3, graph.exits()});
      used->begin_mission(MissionStart{graph, at, 3, graph.exits()});
      const VertexIndex a = ask(*fresh, graph, beliefs, at, 0, 1, 3);
      EXPECT_EQ(a, ask(*used, graph, beliefs, at, 0, 1, 3)) << GetParam() << " at " << at << " (seed " << seed << ")";
      EXPECT_EQ(a, ask(*fresh, graph, beliefs, at, 0, 1, 3)) << GetParam() << " asked twice";
    }
  }
}

// The same two clauses when the query lets a planner simulate sensing (the planners that sample
// worlds and observations then plan on them rather than answer as the risk-aware search).
TEST_P(PlannerContract, KeepsTheContractWhenItCanSimulateSensing) {
  SKIP_A_PLANNER_OF_ITS_MODEL();
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    const Graph graph = random_graph(seed);
    const RandomBeliefs beliefs(graph, seed, 3);
    const auto fresh = make();
    const auto used = make();
    for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
      if (graph.is_exit(at)) {
        continue;
      }
      fresh->begin_mission(MissionStart{graph, at, 3, graph.exits()});
      const VertexIndex next = ask_with_sensing(*fresh, graph, beliefs, at, seed, 3);
      expect_neighbour_or_no_way_out(GetParam(), graph, at, next, seed);
      // Another instance, which planned elsewhere before this mission, answers alike.
      used->begin_mission(MissionStart{graph, at, 3, graph.exits()});
      EXPECT_EQ(ask_with_sensing(*used, graph, beliefs, at, seed, 3), next) << GetParam() << " at " << at;
      EXPECT_EQ(ask_with_sensing(*used, graph, beliefs, at, seed, 3), next) << GetParam() << " asked twice";
    }
  }
}

// The first three clauses again, on queries a mission under FiveLevelsSimulator can pose, so that
// a planner of the scenario's model (`optimal`) is held to them too: at the start, the team has
// observed the start and its out-neighbours (sensing range 1), each showing its image's truth,
// and believes the prior elsewhere; the mission says its modality, simulator and step cap. On
// the random graphs of at most 7 vertices, which every planner solves at its defaults.
TEST_P(PlannerContract, KeepsTheContractOnQueriesAMissionCanPose) {
  static const FiveLevelsSimulator simulator;
  const DangerPmf prior{0.2, 0.2, 0.2, 0.2, 0.2};
  const int tau = 3;
  std::size_t checked = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Graph graph = random_graph(seed);
    if (graph.vertex_count() > 7) {
      continue;
    }
    RandomStream images(seed, RandomPurpose::test, 5);
    std::vector<std::uint32_t> image(graph.vertex_count());
    for (std::uint32_t& i : image) {
      i = static_cast<std::uint32_t>(images.below(kDangerLevels));
    }
    const auto fresh = make();
    const auto used = make();
    for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
      if (graph.is_exit(at)) {
        continue;
      }
      std::vector<std::uint8_t> observed(graph.vertex_count(), 0);
      observed[at] = 1;
      for (const ArcIndex a : graph.out_arcs(at)) {
        observed[graph.arc(a).target] = 1;
      }
      std::vector<DangerPmf> belief(graph.vertex_count(), prior);
      std::vector<double> survival(graph.vertex_count());
      for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
        if (observed[v]) {
          belief[v] = simulator.truth(image[v]);
        }
        survival[v] = survival_probability(belief[v], tau);
      }
      const auto answer = [&](Planner& planner, bool begin) {
        if (begin) {
          MissionStart start{graph, at, tau, graph.exits(), "vision", seed, 1, prior, 4 * graph.vertex_count(),
                             &simulator};
          planner.begin_mission(start);
        }
        RandomStream random(99, RandomPurpose::planner, seed, at);
        const PlanningQuery query{graph, at, belief, survival, 1, tau, graph.exits(), 0, random, {}, true, observed,
                                  "vision", seed, 1, prior, 4 * graph.vertex_count(), &simulator};
        return planner.next_vertex(query);
      };
      const VertexIndex next = answer(*fresh, true);
      expect_neighbour_or_no_way_out(GetParam(), graph, at, next, seed);
      EXPECT_EQ(answer(*fresh, false), next) << GetParam() << " asked twice at " << at << " (seed " << seed << ")";
      EXPECT_EQ(answer(*used, true), next) << GetParam() << " after another mission, at " << at << " (seed " << seed
                                           << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u); // the filter leaves enough graphs to mean something
}

TEST_P(PlannerContract, LeadsToAnExitWhenEverythingIsSafe) {
  SKIP_A_PLANNER_OF_ITS_MODEL();
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    const Graph graph = random_graph(seed);
    std::vector<DangerPmf> belief(graph.vertex_count(), DangerPmf{1, 0, 0, 0, 0});
    std::vector<double> survival(graph.vertex_count(), 1.0);
    const auto planner = make();
    VertexIndex at = 0;
    planner->begin_mission(MissionStart{graph, at, 3, graph.exits()});
    std::uint64_t step = 0;
    for (; step < 4 * graph.vertex_count() && !graph.is_exit(at); ++step) {
      RandomStream random(5, RandomPurpose::planner, seed, step);
      const PlanningQuery query{graph, at, belief, survival, 1, 3, graph.exits(), step, random};
      const VertexIndex next = planner->next_vertex(query);
      ASSERT_NE(next, kNoVertex) << GetParam() << " (seed " << seed << ")";
      at = next;
    }
    EXPECT_TRUE(graph.is_exit(at)) << GetParam() << " walked " << step << " arcs without reaching an exit";
  }
}

// Random closures on the random graphs: vertices (never the current one) and arcs the team knows
// are closed. What is still reachable is searched here over the open arcs only.
struct RandomClosures {
  std::vector<std::uint8_t> vertex, arc;
  RandomClosures(const Graph& graph, std::uint64_t seed, VertexIndex at) {
    RandomStream random(seed, RandomPurpose::test, 3);
    vertex.assign(graph.vertex_count(), 0);
    arc.assign(graph.arc_count(), 0);
    for (VertexIndex v = 0; v < graph.vertex_count(); ++v) {
      vertex[v] = v != at && random.below(5) == 0 ? 1 : 0;
    }
    for (ArcIndex a = 0; a < graph.arc_count(); ++a) {
      arc[a] = random.below(5) == 0 ? 1 : 0;
    }
  }
  bool exit_reachable(const Graph& graph, VertexIndex from) const {
    return testing::exit_reachable_along(graph, from, [&](ArcIndex a) { return !arc[a] && !vertex[graph.arc(a).target]; });
  }
};

TEST_P(PlannerContract, NeverAnswersAKnownClosureAndGivesUpOnlyWhenClosuresCutEveryWay) {
  SKIP_A_PLANNER_OF_ITS_MODEL();
  static const FiveLevelsSimulator simulator;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Graph graph = random_graph(seed);
    const RandomBeliefs beliefs(graph, seed, 3);
    const auto planner = make();
    std::vector<std::uint8_t> observed(graph.vertex_count());
    for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
      if (graph.is_exit(at)) {
        continue;
      }
      for (VertexIndex v = 0; v < graph.vertex_count(); ++v) { // some unobserved: the samplers sample
        observed[v] = (v + seed) % 2 == 0 || v == at ? 1 : 0;
      }
      const RandomClosures closures(graph, seed * 31 + at, at);
      planner->begin_mission(MissionStart{graph, at, 3, graph.exits()});
      RandomStream random(99, RandomPurpose::planner, seed, at);
      PlanningQuery query{graph, at, beliefs.belief, beliefs.survival, 1, 3, graph.exits(), 0, random, {}, true,
                          observed, "vision", seed, 1, DangerPmf{0.2, 0.2, 0.2, 0.2, 0.2}, 4 * graph.vertex_count(),
                          &simulator};
      query.closed = closures.vertex;
      query.closed_arcs = closures.arc;
      query.closures_changed = true;
      const VertexIndex next = planner->next_vertex(query);
      if (next == kNoVertex) {
        EXPECT_FALSE(closures.exit_reachable(graph, at)) << GetParam() << " gave up at " << at << " (seed " << seed << ")";
        continue;
      }
      const std::optional<ArcIndex> arc = graph.find_arc(at, next);
      ASSERT_TRUE(arc.has_value()) << GetParam() << " jumped " << at << " → " << next;
      EXPECT_FALSE(closures.vertex[next]) << GetParam() << " entered closed vertex " << next << " (seed " << seed << ")";
      EXPECT_FALSE(closures.arc[*arc]) << GetParam() << " took closed arc " << at << " → " << next << " (seed " << seed
                                       << ")";
    }
  }
}

// A hazard model the team is told, and the time fields: a planner that forecasts (or ignores them)
// still answers a neighbour, gives up only without a way out, and answers alike when asked twice.
TEST_P(PlannerContract, KeepsTheContractUnderAKnownEvolvingHazard) {
  SKIP_A_PLANNER_OF_ITS_MODEL();
  HazardSpec linear;
  linear.model = HazardModel::linear_spread;
  linear.step = 2;
  linear.segment.assign(1, linear_spread_preset(HazardKind::smoke));
  HazardSpec ignition;
  ignition.model = HazardModel::ignition_spread;
  ignition.ignition.building.rate = 0.2;
  ignition.ignition.segment.assign(1, ignition.ignition.building);
  for (const HazardSpec* spec : {&linear, &ignition}) {
    for (std::uint64_t seed = 0; seed < 100; ++seed) {
      const Graph graph = random_graph(seed);
      const RandomBeliefs beliefs(graph, seed, 3);
      const std::vector<std::uint32_t> segment(graph.vertex_count(), 0);
      const KnownHazard known{*spec, segment};
      std::vector<double> observed_at(graph.vertex_count());
      RandomStream times(seed, RandomPurpose::test, 4);
      for (double& t : observed_at) {
        t = times.below(4) == 0 ? kNeverObserved : 10 * times.uniform();
      }
      const auto fresh = make();
      const auto used = make();
      for (VertexIndex at = 0; at < graph.vertex_count(); ++at) {
        if (graph.is_exit(at)) {
          continue;
        }
        const auto answer = [&](Planner& planner) {
          MissionStart start{graph, at, 3, graph.exits()};
          start.speed = 1.5;
          start.hazard = &known;
          planner.begin_mission(start);
          RandomStream random(99, RandomPurpose::planner, seed, at);
          PlanningQuery query{graph, at, beliefs.belief, beliefs.survival, 1, 3, graph.exits(), 0, random};
          query.time = 12;
          query.speed = 1.5;
          query.observed_at = observed_at;
          query.hazard = &known;
          return planner.next_vertex(query);
        };
        const VertexIndex next = answer(*fresh);
        expect_neighbour_or_no_way_out(GetParam(), graph, at, next, seed);
        EXPECT_EQ(answer(*used), next) << GetParam() << " at " << at << " (seed " << seed << ")";
        EXPECT_EQ(answer(*used), next) << GetParam() << " asked twice";
      }
    }
  }
}

TEST_P(PlannerContract, DeclaresItsParametersAndRefusesUnknownOnes) {
  const PlannerInfo& info = registry.info(GetParam());
  EXPECT_FALSE(info.description.empty());
  const PlannerParameters defaults = registry.resolve(GetParam(), PlannerParameters{});
  EXPECT_EQ(defaults.values().size(), info.parameters.size());
  for (const ParameterSpec& spec : info.parameters) {
    EXPECT_FALSE(spec.doc.empty()) << spec.name;
    EXPECT_EQ(spec.refusal(spec.default_value), std::nullopt) << spec.name;
  }
  PlannerParameters unknown;
  unknown.set("no_such_parameter", std::int64_t{1});
  try {
    (void)registry.create(GetParam(), unknown);
    FAIL() << GetParam() << " accepted an unknown parameter";
  } catch (const PlannerParameterError& error) {
    EXPECT_EQ(error.key(), "no_such_parameter");
    EXPECT_THAT(error.what(), ::testing::HasSubstr("unknown parameter of planner '" + GetParam() + "'"));
  }
}

INSTANTIATE_TEST_SUITE_P(EveryRegisteredPlanner, PlannerContract, ::testing::ValuesIn(contract_registry().names()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

} // namespace
} // namespace hazsim
