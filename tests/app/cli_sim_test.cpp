// The `hazsim map`, `sweep` and `run` commands: outputs, bit-identity across thread counts,
// replays, and one-line errors without partial output.

#include "hazsim/io/h5.hpp"
#include "hazsim/io/text_file.hpp"

#include "sim_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <regex>

namespace hazsim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::expect_one_line_error;
using testing::run_hazsim;
using testing::SmallInputs;

std::vector<std::string> input_options(const SmallInputs& inputs) {
  return {"--dataset", inputs.files.dataset, "--language-cache", inputs.files.language_cache, "--vision-cache",
          inputs.files.vision_cache};
}

ProcessResult sweep(const SmallInputs& inputs, const fs::path& scenario, const fs::path& out,
                    const std::vector<std::string>& environment = {}) {
  std::vector<std::string> arguments{"sweep", scenario.string(), "--out", out.string()};
  const auto options = input_options(inputs);
  arguments.insert(arguments.end(), options.begin(), options.end());
  return run_hazsim(arguments, environment);
}

TEST(CliMap, InfoOfTheSchool) {
  const ProcessResult text = run_hazsim({"map", "info", "--school"});
  ASSERT_EQ(text.exit_status, 0) << text.standard_error;
  EXPECT_THAT(text.standard_output, HasSubstr("vertices            53\n"));
  EXPECT_THAT(text.standard_output, HasSubstr("arcs                130 (65 links"));
  EXPECT_THAT(text.standard_output, HasSubstr("components          1\n"));
  EXPECT_THAT(text.standard_output, HasSubstr("degree              1 – 4\n"));
  EXPECT_THAT(text.standard_output, HasSubstr("diameter            24 arcs"));
  // No exits in the authors' graph, and where the paper's comes from.
  EXPECT_THAT(text.standard_output, HasSubstr("exits               0 (none)\nnote: the authors' graph marks no exit"));
  const ProcessResult json = run_hazsim({"map", "info", "--school", "--json"});
  const auto stats = nlohmann::json::parse(json.standard_output);
  EXPECT_EQ(stats["vertices"], 53);
  EXPECT_EQ(stats["links"], 65);
  EXPECT_EQ(stats["components"], 1);
}

TEST(CliMap, ExportThenInfoIsTheSameMap) {
  testing::TempDir dir;
  const fs::path scenario = fs::path(HAZSIM_TEST_SOURCE_DIR) / ".." / "scenarios" / "iros22.toml";
  const ProcessResult exported = run_hazsim({"map", "export", "--scenario", scenario.string(), "--out", (dir / "s.json").string()});
  ASSERT_EQ(exported.exit_status, 0) << exported.standard_error;
  EXPECT_THAT(exported.standard_output, HasSubstr("54 vertices, 66 links"));
  const ProcessResult original = run_hazsim({"map", "info", "--scenario", scenario.string(), "--json"});
  const ProcessResult again = run_hazsim({"map", "info", (dir / "s.json").string(), "--json"});
  ASSERT_EQ(again.exit_status, 0) << again.standard_error;
  EXPECT_EQ(again.standard_output, original.standard_output);
  EXPECT_THAT(again.standard_output, HasSubstr("\"1\",\n    \"54\""));
}

TEST(CliMap, ErrorsAreOneLine) {
  testing::TempDir dir;
  testing::write_text(dir / "bad.json", R"({"nodes": [{"id": 1}, {"id": 2}], "links": [{"source": 1, "target": 3}]})");
  expect_one_line_error(run_hazsim({"map", "info", (dir / "bad.json").string()}), "bad.json: links[0]: unknown vertex id '3'");
  expect_one_line_error(run_hazsim({"map", "info", (dir / "none.json").string()}), "none.json: cannot open");
  expect_one_line_error(run_hazsim({"map", "info"}), "give exactly one map");
  const ProcessResult failed = run_hazsim({"map", "export", (dir / "bad.json").string(), "--out", (dir / "out.json").string()});
  EXPECT_EQ(failed.exit_status, 2);
  EXPECT_FALSE(fs::exists(dir / "out.json"));
}

TEST(CliMap, GenerateGridWritesAMapThatLoads) {
  testing::TempDir dir;
  const std::string file = (dir / "grid.json").string();
  const ProcessResult generated = run_hazsim({"map", "generate", "grid", "--rows", "5", "--cols", "4", "--out", file});
  ASSERT_EQ(generated.exit_status, 0) << generated.standard_error;
  EXPECT_THAT(generated.standard_output, HasSubstr("20 vertices, 31 links, exits 2, 8, 11, 18; centre vertex 10"));
  const ProcessResult info = run_hazsim({"map", "info", file, "--json"});
  ASSERT_EQ(info.exit_status, 0) << info.standard_error;
  const auto stats = nlohmann::json::parse(info.standard_output);
  EXPECT_EQ(stats["vertices"], 20);
  EXPECT_EQ(stats["exits"].size(), 4u);
}

TEST(CliMap, GenerateGridRefusesBadArgumentsInOneLine) {
  testing::TempDir dir;
  const std::string file = (dir / "grid.json").string();
  expect_one_line_error(run_hazsim({"map", "generate", "grid", "--rows", "0", "--cols", "4", "--out", file}),
                        "a grid needs at least one row and one column, not 0 × 4");
  expect_one_line_error(run_hazsim({"map", "generate", "grid", "--rows", "-3", "--cols", "4", "--out", file}),
                        "--rows");
  expect_one_line_error(run_hazsim({"map", "generate", "grid", "--rows", "5000", "--cols", "5000", "--out", file}),
                        "25000000 vertices; at most 10000000");
  expect_one_line_error(run_hazsim({"map", "generate", "grid", "--rows", "3", "--cols", "3", "--spacing", "0",
                                    "--out", file}),
                        "the spacing must be positive");
  expect_one_line_error(run_hazsim({"map", "generate", "grid", "--rows", "3", "--out", file}), "--cols is required");
  EXPECT_FALSE(fs::exists(file));
}

TEST(CliSweep, WritesResultsAndSummaries) {
  SmallInputs inputs;
  const fs::path out = inputs.dir / "out";
  const ProcessResult result = sweep(inputs, inputs.write_scenario(inputs.scenario_text()), out);
  ASSERT_EQ(result.exit_status, 0) << result.standard_error;
  EXPECT_THAT(result.standard_output, HasSubstr("risk-aware VL-2"));
  EXPECT_THAT(result.standard_output, HasSubstr("SURROGATE"));
  EXPECT_THAT(result.standard_output, HasSubstr("missions/s"));
  EXPECT_THAT(result.standard_error, HasSubstr("sweep: 40/40 runs (100%)")); // not a terminal: plain lines
  const std::string csv = read_file(out / "summary.csv");
  EXPECT_THAT(csv, StartsWith("planner,modality,tau,runs,successes,rate,ci_low,ci_high,cs_low,cs_high,vision_source\n"));
  EXPECT_EQ(testing::line_count(csv), 1 + 14); // header, 14 cells
  EXPECT_THAT(csv, HasSubstr(",surrogate\n"));  // every row names the surrogate
  EXPECT_THAT(read_file(out / "summary.md"), HasSubstr("## τ = 4"));
  EXPECT_TRUE(fs::exists(out / "results.h5"));
}

// The acceptance test of the engine: results.h5 is the same with one thread and with two.
TEST(CliSweep, ResultsAreBitIdenticalOnOneAndTwoThreads) {
  SmallInputs inputs;
  std::string text = inputs.scenario_text();
  text = std::regex_replace(text, std::regex("runs = 40"), "runs = 500");
  text = std::regex_replace(text, std::regex("start = \"s\""), "start = [\"s\", \"a\", \"b\", \"d\"]");
  const fs::path scenario = inputs.write_scenario(text);
  ASSERT_EQ(sweep(inputs, scenario, inputs.dir / "one", {"OMP_NUM_THREADS=1"}).exit_status, 0);
  ASSERT_EQ(sweep(inputs, scenario, inputs.dir / "two", {"OMP_NUM_THREADS=2"}).exit_status, 0);
  const h5::Node one = h5::Node::open_file(inputs.dir / "one" / "results.h5");
  const h5::Node two = h5::Node::open_file(inputs.dir / "two" / "results.h5");
  for (const char* name : {"successes", "runs", "hazard", "step_cap", "stranded", "both", "only_cell", "only_baseline"}) {
    EXPECT_EQ(one.group("cells").read<std::uint64_t>(name), two.group("cells").read<std::uint64_t>(name)) << name;
  }
  for (const char* name : {"rate", "ci_low", "ci_high", "mean_steps", "mean_time", "mean_path_length", "mcnemar_p"}) {
    EXPECT_EQ(one.group("cells").read<double>(name), two.group("cells").read<double>(name)) << name; // exact
  }
  for (const char* name : {"steps", "replans", "final_vertex", "start"}) {
    EXPECT_EQ(one.group("runs").read<std::uint32_t>(name), two.group("runs").read<std::uint32_t>(name)) << name;
  }
  for (const char* name : {"time", "path_length"}) {
    EXPECT_EQ(one.group("runs").read<double>(name), two.group("runs").read<double>(name)) << name;
  }
  EXPECT_EQ(one.group("runs").read<std::uint8_t>("end"), two.group("runs").read<std::uint8_t>("end"));
  EXPECT_EQ(read_file(inputs.dir / "one" / "summary.csv"), read_file(inputs.dir / "two" / "summary.csv"));
  EXPECT_EQ(read_file(inputs.dir / "one" / "results.h5"), read_file(inputs.dir / "two" / "results.h5")); // byte for byte
}

TEST(CliRun, ReplaysTheSweptMissionWithItsTrace) {
  SmallInputs inputs;
  const fs::path scenario = inputs.write_scenario(inputs.scenario_text());
  ASSERT_EQ(sweep(inputs, scenario, inputs.dir / "out").exit_status, 0);
  const h5::Node results = h5::Node::open_file(inputs.dir / "out" / "results.h5");
  const auto modalities = results.group("cells").read_strings("modality");
  const auto taus = results.group("cells").read<std::int32_t>("tau");
  const auto steps = results.group("runs").read<std::uint32_t>("steps");
  const auto ends = results.group("runs").read<std::uint8_t>("end");
  const auto replans = results.group("runs").read<std::uint32_t>("replans");
  const std::size_t cells = modalities.size();
  const char* end_names[] = {"exit", "hazard", "step-cap", "stranded"};
  for (std::size_t c : {3u, 7u, 9u}) { // vision τ=4, VL-2 τ=4, full-knowledge τ=4
    for (std::uint64_t run : {0u, 17u, 39u}) {
      std::vector<std::string> arguments{"run", scenario.string(), "--planner", "risk-aware", "--modality", modalities[c],
                                         "--tau", std::to_string(taus[c]), "--run", std::to_string(run), "--trace",
                                         "--json", (inputs.dir / "trace.json").string()};
      const auto options = input_options(inputs);
      arguments.insert(arguments.end(), options.begin(), options.end());
      const ProcessResult replay = run_hazsim(arguments);
      ASSERT_EQ(replay.exit_status, 0) << replay.standard_error;
      const std::string expected = "run " + std::to_string(run) + ": " + end_names[ends[run * cells + c]] +
                                   " at vertex ";
      EXPECT_THAT(replay.standard_output, HasSubstr(expected));
      EXPECT_THAT(replay.standard_output, HasSubstr("after " + std::to_string(steps[run * cells + c]) + " steps"));
      EXPECT_THAT(replay.standard_output, HasSubstr("observe"));
      const auto trace = nlohmann::json::parse(read_file(inputs.dir / "trace.json"));
      EXPECT_EQ(trace["record"]["steps"], steps[run * cells + c]);
      EXPECT_EQ(trace["path"].size(), steps[run * cells + c] + 1);
      EXPECT_EQ(trace["vertices"].size(), 5u);
      // One decision per planner call, at the vertex the path reached, choosing the path's next one.
      const auto& decisions = trace["decisions"];
      EXPECT_EQ(trace["record"]["replans"], replans[run * cells + c]);
      ASSERT_EQ(decisions.size(), replans[run * cells + c]);
      for (std::size_t k = 0; k < decisions.size(); ++k) {
        EXPECT_EQ(decisions[k]["step"], k);
        EXPECT_EQ(decisions[k]["vertex"], trace["path"][k]);
        if (k + 1 < trace["path"].size()) {
          EXPECT_EQ(decisions[k]["chosen"], trace["path"][k + 1]);
        }
        EXPECT_EQ(decisions[k]["survival"].size(), 5u);
        EXPECT_EQ(decisions[k]["observed"].size(), 5u);
      }
    }
  }
}

// `--json` alone or `--json -`: stdout is the JSON document and nothing else (the very document
// `--json FILE` writes), also with --trace, whose text it replaces; the summary goes to stderr.
TEST(CliRun, JsonWithoutAFilePrintsOnlyTheDocument) {
  SmallInputs inputs;
  const fs::path scenario = inputs.write_scenario(inputs.scenario_text());
  std::vector<std::string> arguments{"run", scenario.string(), "--planner", "risk-aware", "--modality", "VL-2",
                                     "--tau", "2", "--run", "17"};
  const auto options = input_options(inputs);
  arguments.insert(arguments.end(), options.begin(), options.end());
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> all = arguments;
    all.insert(all.end(), more.begin(), more.end());
    const ProcessResult result = run_hazsim(all);
    EXPECT_EQ(result.exit_status, 0) << result.standard_error;
    return result;
  };
  const ProcessResult to_file = with({"--json", (inputs.dir / "trace.json").string()});
  EXPECT_THAT(to_file.standard_output, HasSubstr("trace: "));
  const std::string written = read_file(inputs.dir / "trace.json");
  for (const std::vector<std::string>& more : std::vector<std::vector<std::string>>{
           {"--json"}, {"--json", "-"}, {"--trace", "--json"}, {"--json", "--trace"}}) {
    const ProcessResult piped = with(more);
    EXPECT_EQ(piped.standard_output, written) << more.back();
    EXPECT_TRUE(nlohmann::json::accept(piped.standard_output));
    EXPECT_THAT(piped.standard_error, HasSubstr("run 17: ")) << "the summary, on stderr";
    EXPECT_THAT(piped.standard_error, Not(HasSubstr("observe"))) << "no text trace anywhere";
  }
  EXPECT_FALSE(fs::exists(fs::path("-")));
  arguments.insert(arguments.end(), {"--json", ""});
  expect_one_line_error(run_hazsim(arguments), "--json: the file name is empty");
}

TEST(CliSweep, ScenarioErrorsAreOneLineAndLeaveNoOutput) {
  SmallInputs inputs;
  std::string text = inputs.scenario_text();
  text = std::regex_replace(text, std::regex("taus = \\[2, 4\\]"), "taus = [2, 7]");
  const fs::path out = inputs.dir / "out";
  expect_one_line_error(sweep(inputs, inputs.write_scenario(text), out), "small.toml: line 4 (taus[1]): 7 is out of range 1..5");
  EXPECT_FALSE(fs::exists(out));
  expect_one_line_error(sweep(inputs, inputs.dir / "none.toml", out), "none.toml: cannot open");
  std::vector<std::string> arguments{"run", inputs.write_scenario(inputs.scenario_text()).string(), "--planner", "risk-aware",
                                     "--modality", "VL-9", "--tau", "2", "--run", "0"};
  const auto options = input_options(inputs);
  arguments.insert(arguments.end(), options.begin(), options.end());
  expect_one_line_error(run_hazsim(arguments), "the scenario has no cell risk-aware/VL-9/τ=2");
  arguments[9] = "40";
  arguments[5] = "VL-2";
  expect_one_line_error(run_hazsim(arguments), "--run 40 is outside the scenario's runs 0..39");
}

TEST(CliSweep, AFailingPlannerLeavesNoOutputDirectory) {
  SmallInputs inputs;
  // optimal in the team's belief model refuses full-knowledge at its first mission: a PlannerError.
  const std::string planners = std::string(SmallInputs::kPlanners) +
                               "\n[[planners]]\nname = \"optimal\"\nmodel = \"beliefs\"\nmodalities = [\"full-knowledge\"]\n";
  const fs::path out = inputs.dir / "new" / "out";
  const ProcessResult failed = sweep(inputs, inputs.write_scenario(inputs.scenario_text(planners)), out);
  EXPECT_NE(failed.exit_status, 0) << failed.standard_error;
  EXPECT_THAT(failed.standard_error, HasSubstr("is for modalities that observe"));
  EXPECT_FALSE(fs::exists(out)); // nothing saved, nothing left
  // A directory that was there before stays, as it was.
  fs::create_directories(out);
  (void)sweep(inputs, inputs.dir / "small.toml", out);
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
}

} // namespace
} // namespace hazsim
