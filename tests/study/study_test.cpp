// Scenario families on the small diamond: the family file's checks, the three generators
// (reproducible, whatever the count; valid scenario files), and a study whose scenario, swept
// alone with the same command a user would type, gives the study's numbers.

#include "hazsim/core/error.hpp"
#include "hazsim/results/resumable_sweep.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/study/family.hpp"
#include "hazsim/study/generated_scenario.hpp"
#include "hazsim/study/paper_claims.hpp"
#include "hazsim/study/scenario_generator.hpp"
#include "hazsim/study/study.hpp"
#include "hazsim/study/study_report.hpp"

#include "sim_fixtures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

namespace hazsim {
namespace {

using ::testing::HasSubstr;
using testing::SmallInputs;
namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class StudyTest : public ::testing::Test {
protected:
  SmallInputs inputs;
  PlannerRegistry registry = PlannerRegistry::with_builtins();

  fs::path base() const { return inputs.write_scenario(inputs.scenario_text(), "base.toml"); }

  FamilySpec family(const std::string& generator, std::uint32_t count = 4, const std::string& extra = "") {
    (void)base();
    const std::string text = fmt::format(R"(name = "tiny"
base = "base.toml"
count = {}
runs = 30
{}
[generator]
{}

[[variants]]
name = "range-2"
sensing_range = 2
)",
                                         count, extra, generator);
    return parse_family(text, inputs.write_scenario(text, "family.toml"));
  }

  GeneratedHazards hazards(const FamilySpec& f, std::uint32_t index) {
    const Scenario scenario = load_scenario(f.base, registry);
    return generate_hazards(resolve_generator(f, inputs.dataset), scenario, index, f.file.string());
  }
};

std::string describe(const GeneratedHazards& hazards) {
  std::string text = hazards.summary + (hazards.start ? " start " + std::to_string(*hazards.start) : "");
  for (const GeneratedSegment& segment : hazards.segments) {
    text += fmt::format(" | {} {} {}", segment.name, fmt::join(segment.vertices, ","), fmt::join(segment.scenes, ","));
  }
  return text;
}

TEST_F(StudyTest, GeneratorsAreReproducibleWhateverTheCount) {
  for (const char* generator : {"kind = \"random-segments\"\nseed = 5\nintact_probability = 0.3",
                                "kind = \"random-blobs\"\nseed = 5\nblobs = 1\nradius = 1",
                                "kind = \"decision-point\"\nseed = 5\nradius = 0",
                                "kind = \"fire-spread\"\nseed = 5"}) {
    const FamilySpec few = family(generator, 3), many = family(generator, 50);
    for (std::uint32_t index = 0; index < 3; ++index) {
      EXPECT_EQ(describe(hazards(few, index)), describe(hazards(many, index))) << generator;
    }
    if (std::string_view(generator).find("decision-point") != std::string_view::npos) {
      continue; // the diamond has one decision point and the dataset one hazard scene: nothing to vary
    }
    std::set<std::string> drawn;
    for (std::uint32_t index = 0; index < 20; ++index) {
      drawn.insert(describe(hazards(many, index)));
    }
    EXPECT_GT(drawn.size(), 1u) << generator << ": every scenario alike";
  }
}

TEST_F(StudyTest, TheDefaultScenesAreTheCalmestTestSceneAndTheOthers) {
  const ResolvedGenerator generator = resolve_generator(family("kind = \"random-segments\"\nseed = 1"), inputs.dataset);
  EXPECT_EQ(generator.intact_scene, "Calm/Room_1");
  EXPECT_EQ(generator.hazard_scenes, (std::vector<std::string>{"Fire/Hall_2"}));
}

TEST_F(StudyTest, ADecisionPointIsOnTheBaselinesRouteWithAWayRoundIt) {
  // On the diamond the baseline goes s → a → e (fewest arcs, lower index first); a hazard on a
  // leaves b as the way round; a hazard on e would leave no exit, so it is never chosen.
  const FamilySpec f = family("kind = \"decision-point\"\nseed = 9\nradius = 0", 20);
  for (std::uint32_t index = 0; index < 20; ++index) {
    const GeneratedHazards h = hazards(f, index);
    ASSERT_EQ(h.segments.size(), 2u);
    EXPECT_EQ(h.segments[0].name, "hazard around a");
    EXPECT_EQ(h.segments[0].scenes, (std::vector<std::string>{"Fire/Hall_2"}));
    EXPECT_TRUE(h.segments[1].remaining);
  }
  try {
    hazards(family("kind = \"decision-point\"\nseed = 9\nradius = 3"), 0);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("family.toml: line 6 (generator): scenario 0: no vertex on the baseline's route"));
  }
}

// On the diamond, s is the start and e the exit: the fire starts at a, b or d, each about as
// often, at a rate log-uniform in [rate_low, rate_high]; the base's segments stay as they are.
TEST_F(StudyTest, AFireSpreadScenarioIsTheBaseWithAFireFromAVertexNeitherExitNorStart) {
  const FamilySpec f = family("kind = \"fire-spread\"\nseed = 3\nrate_low = 0.01\nrate_high = 0.16", 200);
  const Scenario base_scenario = load_scenario(f.base, registry);
  std::map<std::string, int> lit;
  std::vector<double> log_rates;
  for (std::uint32_t index = 0; index < 200; ++index) {
    const GeneratedHazards h = hazards(f, index);
    ASSERT_TRUE(h.hazard.has_value());
    ASSERT_EQ(h.segments.size(), base_scenario.segments.size());
    for (std::size_t k = 0; k < h.segments.size(); ++k) {
      EXPECT_EQ(h.segments[k].vertices, base_scenario.segments[k].vertices);
      EXPECT_EQ(h.segments[k].scenes, base_scenario.segments[k].scenes);
    }
    const toml::table& hazard = *h.hazard;
    EXPECT_EQ(hazard["model"].value<std::string>(), "ignition-spread");
    EXPECT_EQ(hazard["known"].value<bool>(), true);
    const toml::array& ignitions = *hazard["ignitions"].as_array();
    ASSERT_EQ(ignitions.size(), 1u);
    ++lit[*ignitions.get(0)->value<std::string>()];
    const double rate = *hazard["rate"].value<double>();
    EXPECT_GE(rate, 0.01);
    EXPECT_LE(rate, 0.16);
    log_rates.push_back(std::log(rate / 0.01) / std::log(16.0));
  }
  EXPECT_EQ(lit.size(), 3u);
  for (const char* id : {"a", "b", "d"}) {
    EXPECT_GT(lit[id], 40) << id; // 200/3 each; 40 is more than 4 sd below
  }
  // Log-uniform: log(rate) uniform on its range, the mean of U(0, 1) within 4 sd of 1/2.
  const double mean = std::accumulate(log_rates.begin(), log_rates.end(), 0.0) / 200.0;
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / 200));
  // A variant with spread_rate_scale is the same fire at a scaled rate, in a valid scenario file.
  const std::string text = "base = \"base.toml\"\ncount = 2\nruns = 30\n[generator]\nkind = \"fire-spread\"\nseed = 3\n"
                           "[[variants]]\nname = \"fast\"\nspread_rate_scale = 4.0\n";
  const FamilySpec scaled = parse_family(text, inputs.write_scenario(text, "fire.toml"));
  const GeneratedHazards h = hazards(scaled, 1);
  const fs::path file = inputs.dir / "elsewhere" / "001-fast.toml";
  fs::create_directories(file.parent_path());
  testing::write_text(file, generated_scenario_text(scaled, read_text(scaled.base), base_scenario, h, 1, &scaled.variants[0]));
  const Scenario scenario = load_scenario(file, registry);
  EXPECT_EQ(scenario.hazard.model, HazardModel::ignition_spread);
  EXPECT_TRUE(scenario.hazard.known);
  EXPECT_DOUBLE_EQ(scenario.hazard.ignition.building.rate, 4.0 * *(*h.hazard)["rate"].value<double>());
}

TEST_F(StudyTest, AFamilysBaseMayExtendAnotherScenario) {
  (void)base();
  // The base of the family lives elsewhere and extends base.toml, adding a planner.
  testing::write_text(inputs.dir / "more" / "extended.toml",
                      "extends = \"../base.toml\"\n\n[[add_planners]]\nname = \"hindsight\"\nmodalities = [\"oracle\"]\n");
  const std::string text = "name = \"tiny\"\nbase = \"more/extended.toml\"\ncount = 2\nruns = 30\n\n[generator]\n"
                           "kind = \"random-segments\"\nseed = 3\n";
  const FamilySpec f = parse_family(text, inputs.write_scenario(text, "family.toml"));
  const std::vector<StudyMember> members = write_study_scenarios(f, registry, inputs.files, inputs.dir / "study");
  ASSERT_EQ(members.size(), 2u);
  for (const StudyMember& member : members) {
    const std::string written = read_text(member.scenario_file);
    EXPECT_THAT(written, ::testing::Not(HasSubstr("extends"))); // the merged keys, anchored: it stands alone
    const Scenario scenario = load_scenario(member.scenario_file, registry);
    ASSERT_EQ(scenario.planners.size(), 3u);
    EXPECT_EQ(scenario.planners[2].label, "hindsight");
    EXPECT_EQ(scenario.runs, 30u);
    EXPECT_EQ(scenario.graph.vertex_count(), 5u);
  }
}

TEST_F(StudyTest, GeneratedScenariosAreValidScenarioFiles) {
  const FamilySpec f = family("kind = \"random-blobs\"\nseed = 2\nblobs = 2\nradius = 1\nhazard_probability = 1");
  const Scenario base_scenario = load_scenario(f.base, registry);
  const GeneratedHazards h = hazards(f, 1);
  const std::string text = generated_scenario_text(f, read_text(f.base), base_scenario, h, 1, &f.variants[0]);
  EXPECT_THAT(text, HasSubstr("# Generated by `hazsim study` from family.toml (generator random-blobs, seed 2)"));
  const fs::path file = inputs.dir / "elsewhere" / "001-range-2.toml";
  fs::create_directories(file.parent_path());
  testing::write_text(file, text);
  const Scenario scenario = load_scenario(file, registry); // a relative map path was anchored
  EXPECT_EQ(scenario.name, "tiny-001-range-2");
  EXPECT_EQ(scenario.runs, 30u);
  EXPECT_EQ(scenario.sensing_range, 2u);
  EXPECT_EQ(scenario.segments.size(), h.segments.size());
}

TEST_F(StudyTest, FamilyFileMistakesAreOneLineAtTheirKey) {
  const auto error_of = [&](const std::string& generator, const std::string& variant) {
    const std::string text = "base = \"base.toml\"\ncount = 2\n[generator]\n" + generator + "\n" + variant;
    try {
      parse_family(text, inputs.write_scenario(text, "bad.toml"));
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error_of("kind = \"random-segments\"\nseed = 1\nblobs = 3", ""),
              HasSubstr("bad.toml: line 6 (generator.blobs): unknown key"));
  EXPECT_THAT(error_of("kind = \"spiral\"\nseed = 1", ""), HasSubstr("(generator.kind): must be \"random-segments\""));
  EXPECT_THAT(error_of("kind = \"random-blobs\"\nseed = 1\nhazard_probability = 2", ""),
              HasSubstr("(generator.hazard_probability): must lie in [0, 1]"));
  EXPECT_THAT(error_of("kind = \"random-blobs\"\nseed = 1", "[[variants]]\nname = \"base\"\nprior = \"uniform\""),
              HasSubstr("(variants[0].name): variant name 'base' is used twice"));
  EXPECT_THAT(error_of("kind = \"random-blobs\"\nseed = 1", "[[variants]]\nname = \"r\"\nsensing_range = 0"),
              HasSubstr("(variants[0].sensing_range): 0 is out of range"));
  EXPECT_THAT(error_of("kind = \"random-blobs\"\nseed = 1", "[[variants]]\nname = \"r\"\nruns = 3"),
              HasSubstr("(variants[0].runs): unknown key"));
  EXPECT_THAT(error_of("kind = \"random-blobs\"\nseed = 1", "[[variants]]\nname = \"r\"\nspread_rate_scale = 2"),
              HasSubstr("(variants[0].spread_rate_scale): only a fire-spread generator draws a spread rate to scale"));
  EXPECT_THAT(error_of("kind = \"fire-spread\"\nseed = 1", "[[variants]]\nname = \"r\"\nspread_rate_scale = 0"),
              HasSubstr("(variants[0].spread_rate_scale): must be a positive number"));
  EXPECT_THAT(error_of("kind = \"fire-spread\"\nseed = 1\nrate_low = 0.1\nrate_high = 0.01", ""),
              HasSubstr("(generator.rate_high): must be at least rate_low"));
  EXPECT_THAT(error_of("kind = \"fire-spread\"\nseed = 1\nradius = 2", ""), HasSubstr("(generator.radius): unknown key"));
  const std::string text = "base = \"base.toml\"\ncount = 2\n[generator]\nkind = \"random-blobs\"\nseed = 1\n"
                           "hazard_scenes = [\"Train/Other_3\"]\n";
  (void)base();
  try {
    StudyOptions options;
    options.directory = inputs.dir / "out";
    options.files = inputs.files;
    run_study(parse_family(text, inputs.write_scenario(text, "train.toml")), registry, options);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_THAT(error.what(), HasSubstr("train.toml: line 3 (generator): 'Train/Other_3' is not a scene of the "
                                        "dataset's test split"));
  }
}

TEST_F(StudyTest, AStudysScenarioSweptAloneGivesTheStudysNumbers) {
  const FamilySpec f = family("kind = \"random-segments\"\nseed = 3\nintact_probability = 0.4", 3);
  StudyOptions options;
  options.directory = inputs.dir / "study";
  options.files = inputs.files;
  const StudyOutcome outcome = run_study(f, registry, options);
  ASSERT_EQ(outcome.members.size(), 6u); // 3 scenarios × (base, range-2)
  EXPECT_EQ(outcome.simulated, 6u);
  const StudyMember& member = outcome.members[3]; // scenario 001, variant range-2
  EXPECT_EQ(member.scenario_file.filename(), "001-range-2.toml");
  // What a user would do: sweep the written scenario file on its own, elsewhere.
  const auto loaded = load_experiment(member.scenario_file, inputs.files, registry);
  ResumableSweepOptions sweep;
  sweep.directory = inputs.dir / "alone";
  const ResumableSweepOutcome alone = run_resumable_sweep(*loaded->experiment, registry, sweep);
  const SweepOutcomes& in_study = outcome.outcomes[3];
  ASSERT_EQ(alone.cells.size(), in_study.cells.size());
  for (std::size_t c = 0; c < alone.cells.size(); ++c) {
    EXPECT_EQ(alone.cells[c].totals.successes, in_study.cells[c].successes) << c;
  }
  EXPECT_EQ(read_text(alone.summary_csv), read_text(member.directory / "summary.csv"));
  // study.csv holds those cells; a second run reuses every sweep and writes the same tables.
  const std::string csv = read_text(outcome.study_csv);
  EXPECT_THAT(csv, HasSubstr("\n001,range-2,risk-aware,no-sensor,2,30,"));
  const StudyOutcome again = run_study(f, registry, options);
  EXPECT_EQ(again.reused, 6u);
  EXPECT_EQ(read_text(again.study_csv), csv);
  EXPECT_EQ(read_text(again.gains_csv), read_text(outcome.gains_csv));
}

TEST_F(StudyTest, AStudysOptionsGiveEveryScenarioItsStoppingKeys) {
  const FamilySpec f = family("kind = \"random-segments\"\nseed = 3\nintact_probability = 0.4", 2);
  StudyOptions options;
  options.directory = inputs.dir / "precise-study";
  options.files = inputs.files;
  options.scenario_keys =
      stopping_keys(0.15, std::nullopt, {"risk-aware/oracle=shortest-path/no-sensor"});
  const StudyOutcome outcome = run_study(f, registry, options);
  ASSERT_EQ(outcome.members.size(), 4u);
  for (std::size_t m = 0; m < outcome.members.size(); ++m) {
    const StudyMember& member = outcome.members[m];
    // Every written scenario, variants too, carries the keys, and its sweep stopped by them.
    const Scenario scenario = load_scenario(member.scenario_file, registry);
    EXPECT_EQ(scenario.precision, 0.15) << member.scenario_file;
    EXPECT_EQ(scenario.comparisons, std::vector<std::string>{"risk-aware/oracle=shortest-path/no-sensor"});
    EXPECT_TRUE(fs::exists(member.directory / "comparisons.csv"));
    const SweepOutcomes& swept = outcome.outcomes[m];
    std::uint64_t fewest = swept.runs;
    for (std::size_t c = 0; c < swept.cells.size(); ++c) {
      fewest = std::min(fewest, swept.cells[c].runs);
      EXPECT_EQ(swept.success[c].size(), swept.cells[c].runs); // the runs the cell simulated, no skipped ones
    }
    EXPECT_LT(fewest, swept.runs) << member.scenario_file; // some cell stopped before the cap
  }
  // study.md says the cells took different runs, not one run count.
  EXPECT_THAT(read_text(outcome.markdown), HasSubstr("(cells stopped by their precision target or comparisons, at most "));
  EXPECT_THROW(stopping_keys(0.5, std::nullopt, {}), UsageError);
  EXPECT_THROW(stopping_keys(std::nullopt, 100, {}), UsageError);
  EXPECT_TRUE(stopping_keys(std::nullopt, std::nullopt, {}).empty());
}

TEST(StudyReport, QuantilesInterpolateBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2, 4}, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(quantile({3, 1, 2, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({5}, 0.75), 5);
  EXPECT_DOUBLE_EQ(quantile({1, 9}, 1), 9);
}

// A sweep of one τ with hand-made runs: cell success vectors decide every verdict.
SweepOutcomes hand_made(const std::vector<std::pair<std::string, std::vector<std::uint8_t>>>& cells) {
  SweepOutcomes sweep;
  sweep.runs = cells.front().second.size();
  for (const auto& [modality, success] : cells) {
    SweepCellOutcome cell;
    cell.planner = "risk-aware";
    cell.modality = modality;
    cell.tau = 2;
    cell.runs = success.size();
    for (std::uint8_t s : success) {
      cell.successes += s;
    }
    cell.rate = static_cast<double>(cell.successes) / static_cast<double>(cell.runs);
    sweep.cells.push_back(cell);
    sweep.success.push_back(success);
  }
  return sweep;
}

TEST(PaperClaims, VerdictsFollowThePairedTests) {
  const std::vector<std::uint8_t> none(40, 0), all(40, 1);
  std::vector<std::uint8_t> half(40, 0);
  for (std::size_t r = 0; r < 20; ++r) {
    half[r] = 1;
  }
  // vision and VL-10 far above no-sensor (20 and 40 discordant pairs: p < 0.05); L-1 equal to it.
  const SweepOutcomes sweep = hand_made({{"no-sensor", none}, {"vision", half}, {"L-1", none}, {"VL-10", all},
                                         {"full-knowledge", half}});
  EXPECT_EQ(claim_verdict(sweep, 0, 2), ClaimVerdict::undecided);  // L-1 is not above no-sensor
  EXPECT_EQ(claim_verdict(sweep, 1, 2), ClaimVerdict::supported);  // vision above L-1
  EXPECT_EQ(claim_verdict(sweep, 2, 2), ClaimVerdict::supported);  // VL-10 highest and above vision
  EXPECT_EQ(claim_verdict(sweep, 3, 2), ClaimVerdict::supported);  // VL-10 above full-knowledge
  EXPECT_EQ(claim_verdict(sweep, 1, 3), ClaimVerdict::not_applicable);
  const SweepOutcomes reversed = hand_made({{"no-sensor", half}, {"vision", none}, {"L-1", all}, {"VL-10", half},
                                            {"full-knowledge", all}});
  EXPECT_EQ(claim_verdict(reversed, 0, 2), ClaimVerdict::contradicted); // vision below no-sensor
  EXPECT_EQ(claim_verdict(reversed, 1, 2), ClaimVerdict::contradicted);
  EXPECT_EQ(claim_verdict(reversed, 2, 2), ClaimVerdict::contradicted); // L-1 above VL-10
  EXPECT_EQ(claim_verdict(reversed, 3, 2), ClaimVerdict::contradicted);
}

} // namespace
} // namespace hazsim
