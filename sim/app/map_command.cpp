// `hazsim map …`: describing, converting and generating maps.

#include "commands.hpp"

#include "hazsim/scenario/map_path.hpp"
#include "hazsim/scenario/scenario_loader.hpp"
#include "hazsim/core/error.hpp"
#include "hazsim/map/floor_plan.hpp"
#include "hazsim/map/graph_stats.hpp"
#include "hazsim/map/map_generators.hpp"
#include "hazsim/map/map_formats.hpp"
#include "hazsim/core/paths.hpp"
#include "hazsim/scenario/scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <memory>

namespace hazsim::cli {
namespace {

// Where a map comes from: a file, the authors' school graph in the data directory, or a scenario.
struct MapChoice {
  std::string file;
  std::string edges;
  bool school = false;
  std::string scenario;
};

void add_map_choice(CLI::App& command, MapChoice& choice) {
  command.add_option("file", choice.file,
                     "a node-link .json map, a hazsim-map .h5 file, a python-igraph pickle (.p), or the authors' *VGraph*.txt "
                     "vertex file; \"@data/…\" is in the data directory");
  command.add_option("--edges", choice.edges, "the authors' edge file (default: the VGraph file's EGraph twin)");
  command.add_flag("--school", choice.school, "the authors' school graph from the data directory");
  command.add_option("--scenario", choice.scenario, "the map of a scenario, with its added vertices and exits");
}

struct LoadedMap {
  Graph graph;
  std::string name;
  std::string note = {}; //!< a line after the text statistics, when the map needs one
};

// A map file named on the command line: "@data/…" as a scenario's [map] writes it (scenario/map_path.hpp).
std::filesystem::path map_argument(const std::string& path) {
  if (!path.starts_with(kDataPathPrefix)) {
    return path;
  }
  const auto resolved = resolve_data_path(path);
  if (!resolved) {
    throw UsageError(fmt::format("{}: {}", path, kNoDataDirectory));
  }
  return *resolved;
}

LoadedMap load_map(const MapChoice& choice) {
  const int given = (choice.file.empty() ? 0 : 1) + (choice.school ? 1 : 0) + (choice.scenario.empty() ? 0 : 1);
  if (given != 1) {
    throw UsageError("give exactly one map: FILE, --school or --scenario SCENARIO");
  }
  if (choice.school) {
    const auto root = paths::locate_data();
    if (!root) {
      throw UsageError("no data directory found: set HAZSIM_DATA, or run `make setup`");
    }
    const auto directory = paths::school_graph_directory(root->directory);
    return {read_authors_graph(directory / "School_Image_VGraph_original.txt",
                               directory / "School_Image_EGraph_original.txt"),
            "school (authors' graph)",
            "the authors' graph marks no exit; the paper's scenario names two, vertex 1 and a vertex 54 it adds "
            "beside 46: "
            "`hazsim map info --scenario scenarios/iros22.toml`"};
  }
  if (!choice.scenario.empty()) {
    Scenario scenario = load_scenario(choice.scenario, PlannerRegistry::with_builtins());
    return {std::move(scenario.graph), scenario.name};
  }
  const std::filesystem::path file = map_argument(choice.file);
  return {read_map(file, choice.edges.empty() ? std::filesystem::path() : map_argument(choice.edges)),
          file.stem().string()};
}

std::string exit_ids(const Graph& graph) {
  std::vector<std::string> ids;
  for (VertexIndex exit : graph.exits()) {
    ids.push_back(graph.vertex(exit).id);
  }
  return fmt::format("{}", fmt::join(ids, ", "));
}

void add_info(CLI::App& map) {
  auto choice = std::make_shared<MapChoice>();
  auto json = std::make_shared<bool>(false);
  auto* command = map.add_subcommand("info", "Print a map's vertices, arcs, components, degrees and diameter");
  add_map_choice(*command, *choice);
  command->add_flag("--json", *json, "print one JSON object");
  auto load_only = std::make_shared<bool>(false);
  command->add_flag("--load-only", *load_only,
                    "only read and check the map; print its size and the time it took to load (no statistics)");
  command->callback([choice, json, load_only] {
    const auto start = std::chrono::steady_clock::now();
    const LoadedMap loaded = load_map(*choice);
    if (*load_only) {
      const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
      fmt::print("map {}: {} vertices, {} links, loaded in {:.3f} s\n", loaded.name, loaded.graph.vertex_count(),
                 loaded.graph.links().size(), took.count());
      return;
    }
    const GraphStats stats = compute_graph_stats(loaded.graph);
    if (*json) {
      fmt::print("{}", graph_stats_json(stats, loaded.graph));
    } else {
      fmt::print("map {}\n{}", loaded.name, graph_stats_text(stats, loaded.graph));
      if (!loaded.note.empty()) {
        fmt::print("note: {}\n", loaded.note);
      }
    }
  });
}

void add_export(CLI::App& map) {
  auto choice = std::make_shared<MapChoice>();
  auto output = std::make_shared<std::string>();
  auto* command = map.add_subcommand("export", "Write a map as NetworkX node-link JSON");
  add_map_choice(*command, *choice);
  command->add_option("--out", *output, "output .json file")->required();
  command->callback([choice, output] {
    const LoadedMap loaded = load_map(*choice);
    write_node_link(loaded.graph, *output, loaded.name);
    fmt::print("map: {} ({} vertices, {} links)\n", *output, loaded.graph.vertex_count(), loaded.graph.links().size());
  });
}

void add_generate(CLI::App& map) {
  auto* generate = map.add_subcommand("generate", "Write a map made by a rule, as node-link JSON or a hazsim-map file");
  generate->require_subcommand(1);
  auto spec = std::make_shared<GridSpec>();
  auto output = std::make_shared<std::string>();
  auto* grid = generate->add_subcommand(
      "grid", "An R x C grid of 4-neighbour links, spacing metres apart; exits in the middle of each outer wall");
  // Ranges are checked by grid_map, whose message names the problem.
  grid->add_option("--rows", spec->rows, "rows R (≥ 1)")->required();
  grid->add_option("--cols", spec->columns, "columns C (≥ 1; R·C ≤ 10⁷)")->required();
  grid->add_option("--spacing", spec->spacing, "metres between neighbours (default 1)");
  grid->add_option("--out", *output, "output file: .h5 or .hdf5 for a binary hazsim-map file, else node-link JSON")
      ->required();
  grid->callback([spec, output] {
    const Graph graph = grid_map(*spec);
    write_map(graph, *output, fmt::format("grid {}x{}", spec->rows, spec->columns));
    fmt::print("map: {} ({} × {} grid: {} vertices, {} links, exits {}; centre vertex {})\n", *output, spec->rows,
               spec->columns, graph.vertex_count(), graph.links().size(), exit_ids(graph), grid_centre(*spec));
  });

  auto building = std::make_shared<BuildingSpec>();
  auto* floors = generate->add_subcommand(
      "building", "F floors of a corridor with R rooms, joined by a stairwell at each end; exits on the ground floor");
  // Ranges are checked by building_map, whose message names the problem.
  floors->add_option("--floors", building->floors, "floors F (1 to 200; floor 0 is the ground floor)")->required();
  floors->add_option("--rooms", building->rooms, "rooms R per floor (1 to 10000)")->required();
  floors->add_option("--seed", building->seed, "draws the rooms' depths and connecting doors")->required();
  floors->add_option("--elevator-time", building->elevator_time,
                     "seconds per floor of an elevator in the corridor's middle (default 0: none)");
  floors->add_option("--out", *output, "output file: .h5 or .hdf5 for a binary hazsim-map file, else node-link JSON")
      ->required();
  floors->callback([building, output] {
    const Graph graph = building_map(*building);
    write_map(graph, *output,
              fmt::format("building {} floors x {} rooms, seed {}", building->floors, building->rooms, building->seed));
    fmt::print("map: {} ({} floors × {} rooms: {} vertices, {} links, exits {}; top floor's last room {})\n", *output,
               building->floors, building->rooms, graph.vertex_count(), graph.links().size(), exit_ids(graph),
               building_room(*building, building->floors - 1, building->rooms - 1));
  });
}

void add_convert(CLI::App& map) {
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto* command = map.add_subcommand(
      "convert", "Convert a map between node-link JSON and the binary hazsim-map file (the form follows OUT's name)");
  command->add_option("in", *input, "the map to read (.json, .h5, a python-igraph pickle .p, or the authors' *VGraph*.txt; \"@data/…\" is in "
                                      "the data directory)")->required();
  command->add_option("out", *output, "the map to write: .h5 or .hdf5 for hazsim-map, else node-link JSON")->required();
  command->callback([input, output] {
    if (std::filesystem::path(*input) == std::filesystem::path(*output)) {
      throw UsageError("map convert: IN and OUT are the same file");
    }
    const std::filesystem::path file = map_argument(*input);
    const Graph graph = read_map(file);
    write_map(graph, *output, file.stem().string());
    fmt::print("map: {} ({} vertices, {} links, {})\n", *output, graph.vertex_count(), graph.links().size(),
               is_map_file_name(*output) ? "hazsim-map" : "node-link JSON");
  });
}

void add_from_plan(CLI::App& map) {
  auto input = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto* command = map.add_subcommand(
      "from-plan", "A map from a floor plan (GeoJSON: rooms as polygons, doors and exits on their walls, stairs)");
  command->add_option("plan", *input, "the plan, a GeoJSON FeatureCollection in metres (docs/data-formats.md)")
      ->required();
  command->add_option("--out", *output, "output file: .h5 or .hdf5 for a binary hazsim-map file, else node-link JSON")
      ->required();
  command->callback([input, output] {
    const FloorPlan plan = read_floor_plan(*input);
    const Graph graph = floor_plan_map(plan, *input);
    write_map(graph, *output, std::filesystem::path(*input).stem().string());
    std::size_t exits = 0;
    for (const PlanDoor& door : plan.doors) {
      exits += door.exit ? 1 : 0;
    }
    fmt::print("map: {} ({} rooms, {} doors, {} exits, {} stairs and elevators: {} vertices, {} links)\n", *output,
               plan.rooms.size(), plan.doors.size() - exits, exits, plan.connections.size(), graph.vertex_count(),
               graph.links().size());
  });
}

} // namespace

void add_map_command(CLI::App& app) {
  auto* map = app.add_subcommand("map", "Describe, convert and generate building maps");
  map->require_subcommand(1);
  add_info(*map);
  add_export(*map);
  add_convert(*map);
  add_generate(*map);
  add_from_plan(*map);
}

} // namespace hazsim::cli
