// `hazsim bench replan`: the risk-aware planner's from-scratch and incremental searches on the same
// replans, recorded from real missions on a map (engine/replan_benchmark.hpp).

#include "commands.hpp"

#include "hazsim/core/error.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/engine/replan_benchmark.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/scenario/experiment_loader.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/io/text_file.hpp"
#include "hazsim/planners/risk_aware_planner.hpp"

#include "lazy_dstar_lite.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

namespace hazsim::cli {
namespace {

struct ReplanBenchOptions {
  bool school = false;
  std::string map;
  std::string grid; // "RxC"
  std::uint64_t runs = 0;
  std::size_t full_limit = 0;
  int rounds = 5;
  bool json = false;
};

// A directory of the benchmark's own files (the map and the scenario), removed when done.
class ScratchDirectory {
public:
  ScratchDirectory()
      : path_(std::filesystem::temp_directory_path() / fmt::format("hazsim-bench-replan-{}", ::getpid())) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  const std::filesystem::path& path() const { return path_; }

private:
  std::filesystem::path path_;
};

GridSpec parse_grid(const std::string& text) {
  GridSpec spec;
  char separator = 0;
  unsigned rows = 0, columns = 0;
  if (std::sscanf(text.c_str(), "%ux%u%c", &rows, &columns, &separator) != 2) {
    throw UsageError(fmt::format("--grid {}: expected ROWSxCOLUMNS, e.g. 100x100", text));
  }
  spec.rows = rows;
  spec.columns = columns;
  return spec;
}

// The map to benchmark, its name, and where missions start ("" = farthest from the exits).
struct BenchMap {
  Graph graph;
  std::string name;
  std::string start_toml;
};

BenchMap bench_map(const ReplanBenchOptions& options) {
  const int given = (options.school ? 1 : 0) + (options.map.empty() ? 0 : 1) + (options.grid.empty() ? 0 : 1);
  if (given != 1) {
    throw UsageError("bench replan: give exactly one map: --school, --map FILE or --grid RxC");
  }
  if (options.school) {
    // The paper's 54-vertex school and its starts, as scenarios/iros22.toml makes them.
    Scenario iros22 = load_scenario(paths::home_directory() / "scenarios" / "iros22.toml",
                                    PlannerRegistry::with_builtins());
    std::vector<std::string> starts;
    for (VertexIndex v : iros22.starts) starts.push_back(iros22.graph.vertex(v).id);
    return {std::move(iros22.graph), "school", fmt::format("start = [{}]", fmt::join(starts, ", "))};
  }
  if (!options.map.empty()) {
    return {read_map(options.map), options.map, ""};
  }
  const GridSpec spec = parse_grid(options.grid);
  Graph graph = grid_map(spec);
  const std::string start = graph.vertex(grid_centre(spec)).id;
  return {std::move(graph), fmt::format("grid {}x{}", spec.rows, spec.columns), "start = " + start};
}

void run_replan_bench(const ReplanBenchOptions& options) {
  const BenchMap map = bench_map(options);
  const std::size_t vertices = map.graph.vertex_count();
  const ScratchDirectory scratch;
  write_node_link(map.graph, scratch.path() / "map.json", map.name);
  ReplanScenarioSpec spec;
  spec.map_toml = "[map]\nfile = \"map.json\"";
  spec.start_toml = map.start_toml;
  // Missions large enough to replan often, small enough to record quickly on a 10^6-vertex map.
  spec.runs = options.runs > 0 ? options.runs : (vertices > 100000 ? 5 : vertices > 1000 ? 20 : 100);
  // Sensing modalities, so that beliefs change as the team walks (oracle and full-knowledge know
  // everything from the start and never replan on news): vision needs only its cache, which
  // `hazsim perceive vision` makes in seconds; VL-3 and VL-10 when the language cache exists too.
  if (!std::filesystem::exists(paths::default_vision_cache())) {
    throw UsageError(fmt::format("bench replan: no vision cache at {}: run `hazsim perceive vision` first "
                                 "(or make experiment)", paths::default_vision_cache().string()));
  }
  spec.modalities = {"vision"};
  if (std::filesystem::exists(paths::default_language_cache())) spec.modalities = {"vision", "VL-3", "VL-10"};
  write_file_atomically(scratch.path() / "scenario.toml", replan_scenario_toml(map.graph, spec));

  const PlannerRegistry registry = PlannerRegistry::with_builtins();
  const auto loaded = load_experiment(scratch.path() / "scenario.toml", ExperimentFiles{}, registry);
  const Experiment& experiment = *loaded->experiment;
  const ReplanRecording recording = record_risk_aware_replans(experiment, registry, spec.runs);
  // The full search costs a whole search per call: on a large map it replays the first calls only.
  const std::size_t full_limit =
      options.full_limit > 0 ? options.full_limit : std::max<std::size_t>(100, 100'000'000 / std::max<std::size_t>(vertices, 1));
  const PlannerParameters& parameters = experiment.scenario().planners.front().parameters;
  bench::LimitPlanner limit(RiskAwarePlanner::parameters().settings(parameters).epsilon);
  const ReplanComparison result =
      compare_replan_searches(recording, experiment.graph(), registry, parameters, experiment.scenario().seed,
                              ReplanBenchSettings{full_limit, options.rounds, &limit});
  if (options.json) {
    nlohmann::ordered_json document = {
        {"map", map.name}, {"vertices", vertices}, {"replans", result.compared},
        {"full_ns", result.full_ns}, {"incremental_ns", result.incremental_ns}, {"ratio", result.ratio},
        {"agreement", result.agreement}, {"touched_mean", result.touched_mean},
        {"incremental_cold_ns", result.incremental_cold_ns}, {"ratio_cold", result.ratio_cold},
        {"incremental_all_ns", result.incremental_all_ns}, {"ratio_all", result.ratio_all},
        {"first_search_ns", result.first_search_ns}, {"overhead_ns", result.overhead_ns},
        {"new_beliefs", result.new_beliefs}, {"recorded_replans", result.replans}, {"missions", result.missions},
        {"recorded_agreement", result.recorded_agreement},
        {"limit_ns", result.limit_ns}, {"ratio_limit", result.ratio_limit},
        {"limit_agreement", result.limit_agreement}, {"start_ns", result.start_ns},
        {"start_limit_ns", result.start_limit_ns}, {"starts", result.starts}, {"rounds", result.rounds},
        {"time", "CPU time of one thread, medians over rounds"},
        {"modalities", spec.modalities}};
    fmt::print("{}\n", document.dump());
    return;
  }
  fmt::print("replan benchmark on {} ({} vertices): {} replans recorded from {} missions "
             "(risk-aware, {}, tau {}; {} runs per cell)\n",
             map.name, vertices, result.replans, result.missions, fmt::join(spec.modalities, ", "),
             fmt::join(spec.taus, ", "), spec.runs);
  fmt::print("  full search          {:12.0f} ns per replan (first {} replans, {} with new beliefs)\n", result.full_ns,
             result.compared, result.new_beliefs);
  fmt::print("  incremental search   {:12.0f} ns per replan (the same replans, each τ's first search shared as in a\n"
             "                       sweep: {:.3f} ms, made once; each mission rolls back to it), {:.1f} vertices touched\n",
             result.incremental_ns, result.first_search_ns / 1e6, result.touched_mean);
  fmt::print("  incremental, cold    {:12.0f} ns per replan (the same replans, a fresh planner: ratio {:.1f}x)\n",
             result.incremental_cold_ns, result.ratio_cold);
  if (result.compared < result.replans) {
    fmt::print("  incremental, cold    {:12.0f} ns per replan over all {} replans (ratio {:.1f}x)\n",
               result.incremental_all_ns, result.replans, result.ratio_all);
  }
  fmt::print("  posing a replan alone {:11.0f} ns (no search; part of every figure above)\n", result.overhead_ns);
  fmt::print("  lazy D* Lite (limit) {:12.0f} ns per replan (the benchmark's own, bench/replan_limit/, on the same\n"
             "                       replans: incremental / limit {:.2f}x; agreement {:.6f})\n",
             result.limit_ns, result.ratio_limit, result.limit_agreement);
  fmt::print("  mission start        {:12.0f} ns incremental, {:.0f} ns limit ({} starts among the replans)\n",
             result.start_ns, result.start_limit_ns, result.starts);
  fmt::print("  ratio {:.1f}x, agreement {:.6f} (same successor on {} of {}); incremental vs recorded {:.6f}\n",
             result.ratio, result.agreement, static_cast<std::size_t>(result.agreement * static_cast<double>(result.compared) + 0.5),
             result.compared, result.recorded_agreement);
  fmt::print("  (CPU time of one thread, medians over {} rounds, each ratio paired within a round)\n", result.rounds);
  if (result.agreement != 1.0 || result.recorded_agreement != 1.0 || result.limit_agreement != 1.0) {
    throw std::runtime_error("bench replan: a search disagreed with the full search (agreement below 1 above)");
  }
}

} // namespace

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Measurements of hazsim's own speed");
  bench->require_subcommand(1);
  auto options = std::make_shared<ReplanBenchOptions>();
  auto* replan = bench->add_subcommand(
      "replan", "Time the risk-aware planner's full and incremental searches on replans recorded from real missions");
  replan->add_flag("--school", options->school, "the paper's school (scenarios/iros22.toml's map and starts)");
  replan->add_option("--map", options->map, "a map file (missions start at the vertex farthest from every exit)");
  replan->add_option("--grid", options->grid, "a generated ROWSxCOLUMNS grid (missions start at its centre)");
  replan->add_option("--runs", options->runs, "runs per cell (default: 100, 20 above 10^3 vertices, 5 above 10^5)");
  replan->add_option("--full-limit", options->full_limit,
                     "replans posed to the full search (default: all up to 1e8 / vertices, at least 100)");
  replan->add_option("--rounds", options->rounds, "rounds of the same replans, each search once per round (default 5)")
      ->check(CLI::Range(1, 1000));
  replan->add_flag("--json", options->json,
                   "one JSON line: map, vertices, replans, full_ns, incremental_ns, ratio, agreement, touched_mean, …");
  replan->callback([options] { run_replan_bench(*options); });
}

} // namespace hazsim::cli
