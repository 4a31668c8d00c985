// The leaderboard on the small inputs: its rows (paired gains, gap closed, timings), its reuse of
// finished sweeps, and its refusals of bad files.

#include "hazsim/study/leaderboard.hpp"

#include "hazsim/core/confidence_sequence.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/solve/mission_solver.hpp"
#include "hazsim/study/leaderboard_report.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace hazsim {
namespace {

using ::testing::HasSubstr;

constexpr const char* kLeaderboard = R"(name = "tiny-board"
runs = 30
taus = [2, 4]
modalities = ["no-sensor", "vision", "oracle"]
timing_runs = 3

[[sets]]
name = "diamond"
scenario = "base.toml"

[[sets]]
name = "blobs"
family = "family.toml"

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "risk-aware"

[[planners]]
name = "spatial"
{}
)";

class LeaderboardTest : public ::testing::Test {
protected:
  testing::SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  LeaderboardSpec spec(const std::string& extra = "") {
    inputs.write_scenario(inputs.scenario_text(), "base.toml");
    inputs.write_scenario("name = \"tiny\"\nbase = \"base.toml\"\ncount = 2\n[generator]\nkind = \"random-blobs\"\n"
                          "seed = 4\nblobs = 1\nradius = 1\n",
                          "family.toml");
    const std::string text = fmt::format(fmt::runtime(kLeaderboard), extra);
    return parse_leaderboard(text, inputs.write_scenario(text, "board.toml"));
  }

  LeaderboardOutcome run(const LeaderboardSpec& board) {
    LeaderboardOptions options;
    options.directory = inputs.dir / "out";
    options.files = inputs.files;
    return run_leaderboard(board, registry, options);
  }
};

const LeaderboardRow& row(const LeaderboardOutcome& outcome, std::string_view set, std::string_view planner,
                          std::string_view modality, int tau) {
  for (const LeaderboardRow& r : outcome.rows) {
    if (r.scenario_set == set && r.planner == planner && r.modality == modality && r.tau == tau) {
      return r;
    }
  }
  throw std::logic_error("no such row");
}

TEST_F(LeaderboardTest, RowsComparePlannersPairedWithTheBaselineAndTheOracle) {
  const LeaderboardOutcome outcome = run(spec());
  // Per set: shortest-path (1 modality) + risk-aware and spatial (3 each) = 7 pairs × (2 τ + mean).
  EXPECT_EQ(outcome.rows.size(), 2u * 7u * 3u);
  EXPECT_EQ(outcome.simulated, 3u); // the scenario and the family's two
  const LeaderboardRow& baseline = row(outcome, "diamond", "shortest-path", "no-sensor", 2);
  EXPECT_EQ(baseline.gain, 0.0);
  EXPECT_EQ(baseline.runs, 30u);
  EXPECT_EQ(row(outcome, "blobs", "risk-aware", "vision", 4).runs, 60u); // two scenarios pooled
  for (const LeaderboardRow& r : outcome.rows) {
    EXPECT_LE(r.gain_low, r.gain + 1e-12) << r.planner << " " << r.modality << " " << r.tau;
    EXPECT_GE(r.gain_high, r.gain - 1e-12);
    if (r.planner == "risk-aware" && r.gap_closed) {
      EXPECT_EQ(*r.gap_closed, 0.0); // the reference closes none of its own gap
    }
    if (r.gap_interval) {
      EXPECT_EQ(r.tau, 0);
      EXPECT_LE(r.gap_interval->low, *r.gap_closed + 1e-12);
      EXPECT_GE(r.gap_interval->high, *r.gap_closed - 1e-12);
    }
    if (r.modality == "oracle") {
      EXPECT_FALSE(r.gap_closed); // nothing between the oracle and itself
    }
    if (r.planner != "shortest-path") {
      EXPECT_GT(r.timed_decisions, 0u);
    }
  }
  // The mean row: rates and gains averaged over τ.
  const LeaderboardRow& t2 = row(outcome, "diamond", "risk-aware", "vision", 2);
  const LeaderboardRow& t4 = row(outcome, "diamond", "risk-aware", "vision", 4);
  const LeaderboardRow& mean = row(outcome, "diamond", "risk-aware", "vision", 0);
  EXPECT_NEAR(mean.rate, (t2.rate + t4.rate) / 2, 1e-12);
  EXPECT_NEAR(mean.gain, (t2.gain + t4.gain) / 2, 1e-12);
  const std::string csv = read_file(outcome.csv);
  EXPECT_THAT(csv, HasSubstr("planner,modality,scenario_set,tau,runs,rate,gain_vs_baseline,gain_ci_low,gain_ci_high,"
                             "gap_closed,us_per_decision"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 42);
  EXPECT_THAT(read_file(outcome.markdown), HasSubstr("## blobs (60 missions per cell)"));
}

TEST_F(LeaderboardTest, APrecisionTargetStopsCellsAndTheRowsPairTheRunsBothSimulated) {
  LeaderboardOptions options;
  options.directory = inputs.dir / "precise";
  options.files = inputs.files;
  options.scenario_keys = stopping_keys(0.2, std::nullopt, {}); // `hazsim study --precision 0.2`
  const LeaderboardOutcome outcome = run_leaderboard(spec(), registry, options);
  const std::uint64_t cap = sequence_runs_for(0.2);
  bool stopped_early = false;
  for (const LeaderboardRow& r : outcome.rows) {
    if (r.tau == 0) {
      continue;
    }
    const std::uint64_t scenarios = r.scenario_set == "blobs" ? 2 : 1;
    EXPECT_LE(r.runs, cap * scenarios) << r.planner << " " << r.modality;
    stopped_early = stopped_early || r.runs < cap * scenarios;
    // Gains pair only the runs both cells simulated: their intervals hold the estimate.
    EXPECT_LE(r.gain_low, r.gain + 1e-12) << r.planner << " " << r.modality << " " << r.tau;
    EXPECT_GE(r.gain_high, r.gain - 1e-12);
  }
  EXPECT_TRUE(stopped_early);
}

TEST_F(LeaderboardTest, ASecondRunReusesEverySweepAndGivesTheSameRows) {
  const LeaderboardSpec board = spec();
  const LeaderboardOutcome first = run(board);
  const LeaderboardOutcome second = run(board);
  EXPECT_EQ(second.simulated, 0u);
  EXPECT_EQ(second.reused, 3u);
  ASSERT_EQ(first.rows.size(), second.rows.size());
  for (std::size_t i = 0; i < first.rows.size(); ++i) {
    EXPECT_EQ(first.rows[i].rate, second.rows[i].rate);
    EXPECT_EQ(first.rows[i].gain_low, second.rows[i].gain_low);
    EXPECT_EQ(first.rows[i].gap_closed, second.rows[i].gap_closed);
  }
}

// A directory set of two diamonds (one with a segment of two scenes, where observing pays) that
// solves the planning limit: the optimum of every cell, the regret and the achievable share.
class LeaderboardLimitTest : public LeaderboardTest {
protected:
  LeaderboardSpec limit_spec(std::uint64_t max_states) {
    std::filesystem::create_directories(inputs.dir / "small");
    std::string fixed = inputs.scenario_text();
    fixed.replace(fixed.find("diamond.json"), 12, "../diamond.json");
    inputs.write_scenario(fixed, "small/a-fixed.toml");
    std::string mixed = fixed;
    mixed.replace(mixed.find("vertices = [\"s\", \"a\", \"d\", \"e\"]"), 31, "vertices = [\"s\", \"d\", \"e\"]");
    mixed.replace(mixed.find("vertices = [\"b\"]"), 16, "vertices = [\"a\", \"b\"]");
    mixed.replace(mixed.find("scenes = [\"Fire/Hall_2\"]"), 24, "scenes = [\"Calm/Room_1\", \"Fire/Hall_2\"]");
    inputs.write_scenario(mixed, "small/b-mixed.toml");
    const std::string text = fmt::format(R"(name = "limit-board"
runs = 60
taus = [2, 4]
modalities = ["no-sensor", "vision", "oracle"]
timing_runs = 2

[[sets]]
name = "small"
directory = "small"
solve_max_states = {}

[[planners]]
name = "shortest-path"
modalities = ["no-sensor"]

[[planners]]
name = "risk-aware"
)",
                                         max_states);
    return parse_leaderboard(text, inputs.write_scenario(text, "limit-board.toml"));
  }
};

TEST_F(LeaderboardLimitTest, RowsGiveTheExactOptimumTheRegretAndTheAchievableShare) {
  const LeaderboardOutcome outcome = run(limit_spec(100000));
  // The optima the rows use are hazsim solve's, scenario by scenario.
  for (const std::string modality : {"no-sensor", "vision", "oracle"}) {
    for (int tau : {2, 4}) {
      double sum = 0;
      for (const std::string number : {"000", "001"}) {
        const auto loaded = load_experiment(inputs.dir / "out" / "sets" / "small" / "scenarios" / (number + ".toml"),
                                            inputs.files, registry, {.records = RecordsMode::none});
        sum += solve_mission(*loaded->experiment, *parse_modality(modality), tau).success;
      }
      const LeaderboardRow& r = row(outcome, "small", "risk-aware", modality, tau);
      ASSERT_TRUE(r.limit && r.limit->optimal_rate && r.limit->regret) << modality << " " << tau;
      EXPECT_EQ(r.limit->solved, 2u);
      EXPECT_NEAR(*r.limit->optimal_rate, sum / 2, 1e-12);
      // Every scenario solved: the regret is the optimum minus the planner's pooled rate.
      EXPECT_NEAR(r.limit->regret->mean, *r.limit->optimal_rate - r.rate, 1e-12);
    }
  }
  for (const LeaderboardRow& r : outcome.rows) {
    ASSERT_TRUE(r.limit && r.limit->regret);
    // No planner does better than the optimum beyond its own interval.
    EXPECT_GE(r.limit->regret->interval.high, 0.0) << r.planner << " " << r.modality << " " << r.tau;
  }
  // The achievable share: (optimal − risk-aware) / (risk-aware with oracle − risk-aware), same runs.
  const LeaderboardRow& vision = row(outcome, "small", "risk-aware", "vision", 0);
  const LeaderboardRow& oracle = row(outcome, "small", "risk-aware", "oracle", 0);
  if (oracle.rate - vision.rate > 1e-12) {
    ASSERT_TRUE(vision.limit->achievable_share);
    EXPECT_NEAR(vision.limit->achievable_share->mean, (*vision.limit->optimal_rate - vision.rate) / (oracle.rate - vision.rate),
                1e-12);
  }
  EXPECT_FALSE(oracle.limit->achievable_share); // no headroom between the oracle and itself
  const std::string csv = read_file(outcome.csv);
  EXPECT_THAT(csv, HasSubstr(",optimal_rate,regret,regret_ci_low,regret_ci_high,achievable_share,achievable_ci_low,"
                             "achievable_ci_high,limit_solved,limit_members"));
  EXPECT_THAT(read_file(outcome.markdown), HasSubstr("**The planning limit.**"));
  const std::string cells = read_file(inputs.dir / "out" / "sets" / "small" / "limit.csv");
  EXPECT_EQ(std::count(cells.begin(), cells.end(), '\n'), 1 + 2 * 3 * 2); // scenarios × modalities × τ
}

TEST_F(LeaderboardLimitTest, ASecondRunReusesTheSolvedLimit) {
  const LeaderboardSpec board = limit_spec(100000);
  run(board);
  const std::string first = read_file(inputs.dir / "out" / "sets" / "small" / "limit.csv");
  run(board);
  // The solving times are measured afresh when a cell is solved again; the same bytes mean reuse.
  EXPECT_EQ(read_file(inputs.dir / "out" / "sets" / "small" / "limit.csv"), first);
}

TEST_F(LeaderboardLimitTest, CellsBeyondTheStateLimitAreLeftOutAndSaySo) {
  const LeaderboardOutcome outcome = run(limit_spec(1));
  const LeaderboardRow& vision = row(outcome, "small", "risk-aware", "vision", 0);
  ASSERT_TRUE(vision.limit);
  EXPECT_LT(vision.limit->solved, 2u); // the mixed diamond needs more than one information state
  EXPECT_EQ(vision.limit->members, 2u);
  EXPECT_THAT(read_file(inputs.dir / "out" / "sets" / "small" / "limit.csv"), HasSubstr("information states"));
}

TEST_F(LeaderboardTest, ALeaderboardExtendsAnotherAndAddsPlanners) {
  const LeaderboardSpec base = spec();
  std::filesystem::create_directories(inputs.dir / "mine");
  const auto child = inputs.write_scenario("extends = \"../board.toml\"\nruns = 12\n"
                                           "[[add_planners]]\nname = \"hindsight\"\nsamples = 4\n",
                                           "mine/my-board.toml");
  const std::optional<LeaderboardSpec> found = load_leaderboard_if_one(child);
  ASSERT_TRUE(found); // a leaderboard through its extends alone
  const LeaderboardSpec& mine = *found;
  EXPECT_EQ(mine.name, "my-board"); // its own name, not the base's
  EXPECT_EQ(mine.runs, 12u);
  EXPECT_EQ(mine.planners.size(), base.planners.size() + 1);
  ASSERT_EQ(mine.sets.size(), base.sets.size());
  // Relative to the base file, which wrote them.
  EXPECT_EQ(mine.sets[0].scenario, base.sets[0].scenario.lexically_normal());
  EXPECT_EQ(mine.sets[1].family, base.sets[1].family.lexically_normal());
  EXPECT_THAT(mine.text, HasSubstr("extends")); // what ran names the chain
}

TEST(ShippedLeaderboard, ReadsAndMeasuresTheSmallSetAgainstItsLimit) {
  const LeaderboardSpec spec =
      load_leaderboard(std::filesystem::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "scenarios" / "leaderboard.toml");
  const auto small = std::find_if(spec.sets.begin(), spec.sets.end(), [](const LeaderboardSet& set) { return set.name == "small"; });
  ASSERT_NE(small, spec.sets.end());
  EXPECT_TRUE(small->solve_max_states);
  EXPECT_TRUE(std::filesystem::is_directory(small->directory));
  EXPECT_THAT(spec.modalities_of(*small), ::testing::Contains("oracle")); // the achievable share needs it
}

TEST_F(LeaderboardTest, RefusesBadFilesNamingThePlace) {
  const auto error_of = [&](const std::string& text) {
    return testing::input_error_message([&] { parse_leaderboard(text, inputs.dir / "bad.toml"); });
  };
  EXPECT_THAT(error_of("modalities = [\"vision\"]\n[[sets]]\nname = \"a\"\nscenario = \"x.toml\"\nfamily = \"y.toml\"\n"
                       "[[planners]]\nname = \"risk-aware\"\n"),
              HasSubstr("one of a `scenario`, a `family` or a `directory`"));
  EXPECT_THAT(error_of("modalities = [\"vision\"]\n[[sets]]\nname = \"a\"\ndirectory = \"nowhere\"\n"),
              HasSubstr("is not a directory"));
  EXPECT_THAT(error_of("modalities = [\"sonar\"]\n[[sets]]\nname = \"a\"\nscenario = \"x.toml\"\n"),
              HasSubstr("unknown modality 'sonar'"));
  EXPECT_THAT(error_of("modalities = [\"vision\"]\nrunz = 3\n[[sets]]\nname = \"a\"\nscenario = \"x.toml\"\n"
                       "[[planners]]\nname = \"risk-aware\"\n[[planners]]\nname = \"shortest-path\"\n"),
              HasSubstr("runz"));
  EXPECT_THAT(error_of("modalities = [\"vision\"]\n[[sets]]\nname = \"a\"\nscenario = \"x.toml\"\n"
                       "[[planners]]\nname = \"risk-aware\"\n"),
              HasSubstr("the baseline 'shortest-path' is not the label of one of the [[planners]]"));
}

} // namespace
} // namespace hazsim
