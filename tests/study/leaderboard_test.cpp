// The leaderboard on the small inputs: its rows (paired gains, gap closed, timings), its reuse of
// finished sweeps, and its refusals of bad files.

#include "hazsim/study/leaderboard.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/io/text_file.hpp"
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

TEST_F(LeaderboardTest, RefusesBadFilesNamingThePlace) {
  const auto error_of = [&](const std::string& text) {
    return testing::input_error_message([&] { parse_leaderboard(text, inputs.dir / "bad.toml"); });
  };
  EXPECT_THAT(error_of("modalities = [\"vision\"]\n[[sets]]\nname = \"a\"\nscenario = \"x.toml\"\nfamily = \"y.toml\"\n"
                       "[[planners]]\nname = \"risk-aware\"\n"),
              HasSubstr("either a `scenario` or a `family`"));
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
